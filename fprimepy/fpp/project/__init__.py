"""A topology as an F Prime C++ project that builds against the real framework.

::

    from fprimepy.fpp.project import fprime_project, write_project
    project = fprime_project(load_topology("topologies/ref.yaml"), Path("../shared/fprime"), out)
    write_project(project, out)   # then: cd out/Ref && fprime-util generate && fprime-util build

fprimepy's services become F Prime's own components (:mod:`.services`), the deployment follows
F Prime's ``Ref`` (:mod:`.deployment`), user components get C++ skeletons (:mod:`.cpp`) and the
mission components are generated in full (:mod:`.mission`).
"""

from fprimepy.fpp.project.layout import MARKER, ProjectFile, merge_sections
from fprimepy.fpp.project.project import FprimeProject, fprime_project, write_project

__all__ = (
    "MARKER",
    "FprimeProject",
    "ProjectFile",
    "fprime_project",
    "merge_sections",
    "write_project",
)
