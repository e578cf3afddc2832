"""Opening a ground session for the command line: a deployment in this process, or a connection.

A connection takes its dictionary from ``--dictionary FILE`` or ``$FPRIMEPY_DICTIONARY`` when one is
given, otherwise from the server (:mod:`fprimepy.gds.dictlink`).
"""

from __future__ import annotations

import os
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from datetime import datetime
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, RuntimeFault
from fprimepy.gds.address import parse_address
from fprimepy.gds.auth import token_option
from fprimepy.gds.dictionary import Dictionary, load_dictionary
from fprimepy.gds.ground import LocalGround, RemoteGround

__all__ = ("DICTIONARY_ENV", "default_log_dir", "open_ground", "remote_dictionary")

DICTIONARY_ENV = "FPRIMEPY_DICTIONARY"


def remote_dictionary(path: str | None) -> Dictionary | None:
    """The dictionary for ``--connect`` given here: ``--dictionary`` or ``$FPRIMEPY_DICTIONARY``.

    ``None`` when neither is given: the server sends its own.

    Raises:
        InputError: if the file cannot be read as a dictionary or a topology.
    """
    chosen = path or os.environ.get(DICTIONARY_ENV)
    return load_dictionary(chosen) if chosen else None


def default_log_dir() -> Path:
    return Path("gds-logs") / datetime.now().strftime("%Y%m%d-%H%M%S")


@asynccontextmanager
async def open_ground(
    *,
    topology: str | None,
    connect: str | None,
    dictionary: str | Dictionary | None,
    virtual_time: bool = False,
    overrides: dict[str, dict[str, Any]] | None = None,
    prepare: Callable[[Any], None] | None = None,
    token_file: str | None = None,
) -> AsyncIterator[Any]:
    """A running :class:`~fprimepy.gds.ground.Ground`: ``topology`` runs here, ``connect`` attaches.

    ``dictionary`` (a file, or one already loaded) is for ``connect``; without it the server's is
    used; ``token_file`` (or ``$FPRIMEPY_TOKEN_FILE``) holds the token a server may ask for
    (:mod:`fprimepy.gds.auth`). ``prepare(ground)`` is called before the deployment starts (so it sees the start-up
    events).

    Raises:
        InputError: if neither or both are given, or the server cannot give its dictionary.
        RuntimeFault: if the connection fails.
    """
    if (topology is None) == (connect is None):
        raise InputError("give a TOPOLOGY to run here, or --connect HOST:PORT, not both")
    if connect is None and token_file is not None:
        raise InputError("--token-file is for --connect")
    if connect is not None:
        host, port = parse_address(connect, option="--connect")
        given = dictionary if isinstance(dictionary, Dictionary) else remote_dictionary(dictionary)
        remote = RemoteGround(given, hold=True, token=token_option(token_file))
        try:
            await remote.connect(host, port)
        except ConnectionError as exc:
            raise RuntimeFault(str(exc)) from None
        if prepare is not None:
            prepare(remote)
        remote.release()  # what came while connecting reaches the listeners prepare() added
        try:
            yield remote
        finally:
            await remote.close()
        return
    from fprimepy.core.clock import VirtualClock
    from fprimepy.topology import Deployment, load_topology

    assert topology is not None
    loaded = load_topology(topology)
    clock = VirtualClock(autojump=True) if virtual_time else None
    deployment = Deployment(loaded, clock=clock, overrides=overrides)
    local = LocalGround(deployment)
    if prepare is not None:
        prepare(local)
    async with deployment.running():
        yield local
