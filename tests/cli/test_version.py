"""``fprimepy --version`` prints the installed package's version."""

from __future__ import annotations

import pytest

from fprimepy.cli import main
from fprimepy.version import VERSION


def test_version_prints_the_package_version_and_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"fprimepy {VERSION}\n"
    assert VERSION[0].isdigit()
