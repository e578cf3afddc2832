"""fprimepy's component library: ``svc`` (framework services) and ``demo`` (the reference deployment)."""
