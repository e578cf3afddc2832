"""``fprimepy cmd --connect HOST:PORT MNEMONIC ARGS...``: send one command, exit with its response.

The dictionary comes from the server (a ``fprimepy run --serve``) unless ``--dictionary FILE`` (or
``$FPRIMEPY_DICTIONARY``) gives one; a server that does not send it within ``--timeout`` (at most
5 s) exits 2, suggesting ``--dictionary``.

The exit status is the ``Fw.CmdResponse`` code (0 OK, 1 INVALID_OPCODE, 2 VALIDATION_ERROR,
3 FORMAT_ERROR, 4 EXECUTION_ERROR, 5 BUSY); 124 if no response came within ``--timeout``. A bad
command line (unknown command, arguments that do not fit) exits 2 before anything is sent.

The response is this command's own, sent to this connection alone (:mod:`fprimepy.gds.cmdlink`):
not another client's command with the same opcode, and whatever the event filters.
"""

from __future__ import annotations

import argparse

from fprimepy.cli._ground_options import add_token_option
from fprimepy.cli._import_path import add_import_path_option

__all__ = ("EXIT_NO_RESPONSE", "register")

EXIT_NO_RESPONSE = 124


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "cmd",
        help="send one command to a deployment; exit status = its response",
        description="Send one command to a 'fprimepy run --serve' and exit with its response code. "
        "The dictionary comes from the server; --dictionary FILE overrides it.",
    )
    p.add_argument("--connect", required=True, metavar="HOST:PORT", help="a 'fprimepy run --serve'")
    p.add_argument(
        "--dictionary",
        default=None,
        metavar="FILE",
        help="JSON dictionary or topology YAML (default: the server's)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="wait this long for the response (and at most 5 s for the server's dictionary)",
    )
    add_token_option(p)
    add_import_path_option(p)
    p.add_argument("command", metavar="MNEMONIC", help="instance.COMMAND")
    p.add_argument("args", nargs="*", metavar="ARG", help="the command's arguments")
    p.set_defaults(func=_cmd)


def _cmd(args: argparse.Namespace) -> int:
    import asyncio

    from rich.console import Console

    from fprimepy.core.fw import CmdResponse
    from fprimepy.errors import InputError, RuntimeFault
    from fprimepy.gds.address import parse_address
    from fprimepy.gds.auth import token_option
    from fprimepy.gds.codec import encode_args
    from fprimepy.gds.dictionary import CommandDef, Dictionary
    from fprimepy.gds.dictlink import DICTIONARY_WAIT
    from fprimepy.gds.ground import RemoteGround
    from fprimepy.gds.session import remote_dictionary

    host, port = parse_address(args.connect, option="--connect")
    if args.timeout <= 0:
        raise InputError(f"--timeout must be positive, not {args.timeout:g}")

    def checked(dictionary: Dictionary) -> tuple[CommandDef, bytes]:
        definition = dictionary.command(args.command)
        try:
            return definition, encode_args(definition, list(args.args))
        except ValueError as exc:
            raise InputError(f"{definition.name}: {exc}") from None

    given = remote_dictionary(args.dictionary)
    token = token_option(args.token_file)
    if given is not None:
        checked(given)  # a bad command line fails before connecting
    console = Console(highlight=False)
    definition: CommandDef | None = None

    async def main() -> CmdResponse | None:
        nonlocal definition
        ground = RemoteGround(given, token=token)
        try:
            await ground.connect(host, port, dictionary_within=min(args.timeout, DICTIONARY_WAIT))
        except ConnectionError as exc:
            raise RuntimeFault(str(exc)) from None
        try:
            definition, encoded = checked(ground.dictionary)  # nothing is sent if it is bad
            return await ground.send_encoded(definition, encoded, within=args.timeout)
        except TimeoutError:
            return None
        finally:
            await ground.close()

    response = asyncio.run(main())
    assert definition is not None
    if response is None:
        console.print(f"{definition.name}: no response within {args.timeout:g} s")
        return EXIT_NO_RESPONSE
    console.print(f"{definition.name}: {response.name}")
    return int(response)
