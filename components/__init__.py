"""fprimepy's component library (``fprimepy.components``, the repository's ``components/`` folder):
``svc`` (framework services), ``mission`` (the mission layers), ``sim`` (the simulator's vehicles)
and ``demo`` (the reference deployment). Import them by their subpackages."""

__all__: tuple[str, ...] = ()
