"""Starting points for users, as ``fprime-util new`` makes them (``fprimepy new``): a component and
its unit test (:func:`new_component`), a deployment (:func:`new_deployment`) and a mission project
(:func:`new_mission`). The files' text is in :mod:`fprimepy.scaffold.templates`."""

from fprimepy.scaffold.new import (
    KINDS,
    Kind,
    Scaffold,
    component_files,
    deployment_files,
    mission_files,
    new_component,
    new_deployment,
    new_mission,
    snake_case,
    write_new,
)

__all__ = (
    "KINDS",
    "Kind",
    "Scaffold",
    "component_files",
    "deployment_files",
    "mission_files",
    "new_component",
    "new_deployment",
    "new_mission",
    "snake_case",
    "write_new",
)
