"""Every verb says what it does, and every option and argument has a help text."""

from __future__ import annotations

import argparse

import pytest

from fprimepy.cli import build_parser


def _verbs(parser: argparse.ArgumentParser, prefix: str = "") -> dict[str, argparse.ArgumentParser]:
    """Every verb and sub-verb (``fpp project``, ``log show`` ...) by its words."""
    found = {}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                words = f"{prefix}{name}"
                found[words] = sub
                found.update(_verbs(sub, words + " "))
    return found


VERBS = _verbs(build_parser())


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_verb_has_a_description(verb: str) -> None:
    assert VERBS[verb].description, f"fprimepy {verb} --help has no description"


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_option_and_argument_has_help(verb: str) -> None:
    missing = [
        "/".join(a.option_strings) or a.dest
        for a in VERBS[verb]._actions
        if not isinstance(a, argparse._HelpAction | argparse._SubParsersAction) and not a.help
    ]
    assert missing == [], f"fprimepy {verb}: no help for {missing}"


def test_synth_explain_help_is_the_explanations_own(capsys: pytest.CaptureFixture[str]) -> None:
    from fprimepy.cli import main

    with pytest.raises(SystemExit) as stop:
        main(["synth", "explain", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: fprimepy synth explain ")
    assert "counterstrategy" in out
    assert "--max-states" not in out
    with pytest.raises(SystemExit):
        main(["synth", "--help"])
    assert capsys.readouterr().out.startswith("usage: fprimepy synth [-h]")
