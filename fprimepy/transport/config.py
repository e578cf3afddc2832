"""Where a node listens and whom it connects to, and the Zenoh configuration that says so.

Never Zenoh's default configuration: it scouts by multicast and listens on every interface. A node's
configuration is explicit: a mode (``peer``, ``client`` or ``router``), ``listen`` and ``connect``
endpoints (``tcp/127.0.0.1:7447``), multicast scouting off unless asked for, gossip off.

The endpoints of every node can be kept next to the topology in ``<topology>.nodes.yaml``
(:func:`assign_nodes <fprimepy.transport.assign.assign_nodes>` writes it)::

    nodes:
      ground: {listen: [tcp/127.0.0.1:7447]}
      rescap: {listen: [tcp/127.0.0.1:7448], connect: [ground]}
      rescar: {listen: [tcp/127.0.0.1:7449], connect: [ground, rescap]}
    offline:                       # per connection: what async messages do while the peer is away
      resCapExecutor.signalOut[0]: drop      # default: buffer (delivered after reconnection)

A ``connect`` entry is an endpoint or the name of another node (meaning that node's listen endpoints).

Security is opt-in, per node, in Zenoh's own terms (see ``docs/formats/nodes.md``):

* ``tls:`` the certificates of ``tls/`` (and ``quic/``) endpoints, Zenoh's ``transport/link/tls``:
  ``root_ca_certificate`` (the authority that signed the other nodes' certificates),
  ``listen_certificate`` and ``listen_private_key`` (this node's, when it listens on ``tls/...``;
  required then), ``connect_certificate`` and ``connect_private_key`` (presented when connecting,
  for mutual TLS), ``enable_mtls`` and ``verify_name_on_connect`` (true or false);
* ``auth:`` Zenoh's user-password authentication, ``transport/auth/usrpwd``: ``user`` and
  ``password_file`` (a file whose first line is the password: never a password in this file) to
  present, ``dictionary_file`` (``user:password`` lines) to check the nodes that connect here.

Relative paths are relative to the nodes file's folder; every file named must exist::

    nodes:
      ground:
        listen: [tls/127.0.0.1:7447]
        tls: {root_ca_certificate: certs/ca.pem, listen_certificate: certs/ground.pem,
              listen_private_key: certs/ground.key}
        auth: {dictionary_file: secrets/users.txt}
      rescap:
        connect: [ground]
        tls: {root_ca_certificate: certs/ca.pem}
        auth: {user: rescap, password_file: secrets/rescap.password}
"""

from __future__ import annotations

import json
import os
import re
import stat
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from fprimepy.errors import InputError, Location
from fprimepy.files import FileRefusedError, read_limited
from fprimepy.reading import YamlLoader, read_text, yaml_error

__all__ = (
    "AuthConfig",
    "Mode",
    "NodeConfig",
    "NodesFile",
    "OfflinePolicy",
    "TlsConfig",
    "nodes_file_path",
    "parse_endpoint",
    "read_nodes_file",
    "zenoh_config",
)

Mode = Literal["peer", "client", "router"]
OfflinePolicy = Literal["buffer", "drop"]

_ENDPOINT = re.compile(r"^(tcp|udp|tls|quic|ws|unixsock-stream)/(.+)$")


def parse_endpoint(text: str, *, option: str = "endpoint") -> str:
    """A Zenoh endpoint (``tcp/127.0.0.1:7447``); ``HOST:PORT`` alone means ``tcp/HOST:PORT``.

    Raises:
        InputError: if it is neither.
    """
    text = text.strip()
    if _ENDPOINT.match(text):
        return text
    host, sep, port = text.rpartition(":")
    if sep and host and port.isdigit() and int(port) < 65536:
        return f"tcp/{host}:{port}"
    raise InputError(
        f"{option}: {text!r} is not an endpoint (write tcp/127.0.0.1:7447 or 127.0.0.1:7447)"
    )


PASSWORD_LIMIT = 4096
"""The most bytes of a password file."""

_TLS_SCHEMES = ("tls", "quic")  # the links whose certificates are Zenoh's transport/link/tls


@dataclass(frozen=True)
class TlsConfig:
    """Zenoh's ``transport/link/tls`` settings of a node; ``None`` leaves Zenoh's default."""

    root_ca_certificate: Path | None = None
    """The authority that signed the certificates of the nodes this one talks to."""
    listen_certificate: Path | None = None
    listen_private_key: Path | None = None
    connect_certificate: Path | None = None
    """Presented when connecting (mutual TLS)."""
    connect_private_key: Path | None = None
    enable_mtls: bool | None = None
    verify_name_on_connect: bool | None = None


@dataclass(frozen=True)
class AuthConfig:
    """Zenoh's user-password authentication (``transport/auth/usrpwd``) of a node.

    ``user`` and the password are presented when connecting; ``dictionary_file`` (``user:password``
    lines) is what this node checks the nodes that connect to it against. The password comes from
    ``password_file`` (its first line); it is never shown by ``repr``.
    """

    user: str | None = None
    password_file: Path | None = None
    dictionary_file: Path | None = None
    password: str | None = field(default=None, repr=False)
    """The first line of ``password_file`` (read by :func:`read_nodes_file`)."""


@dataclass(frozen=True)
class NodeConfig:
    """One node's Zenoh session settings."""

    name: str
    mode: Mode = "peer"
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    multicast: bool = False
    gossip: bool = False
    timeout: float = 2.0
    """Seconds a sync or guarded call to another node waits for its reply."""
    wait: float = 10.0
    """Seconds to wait at start for the nodes this one exchanges with (then start anyway)."""
    tls: TlsConfig | None = None
    auth: AuthConfig | None = None


@dataclass(frozen=True)
class NodesFile:
    """The contents of a ``<topology>.nodes.yaml``."""

    nodes: dict[str, NodeConfig] = field(default_factory=dict)
    offline: dict[str, OfflinePolicy] = field(default_factory=dict)

    def node(self, name: str) -> NodeConfig:
        """The node's settings with ``connect`` entries that name nodes resolved to endpoints."""
        config = self.nodes.get(name, NodeConfig(name))
        connect: list[str] = []
        for entry in config.connect:
            other = self.nodes.get(entry)
            connect.extend(other.listen if other is not None else (entry,))
        return replace(config, connect=tuple(connect))


def nodes_file_path(topology_path: Path | str) -> Path:
    """``folder/topology.nodes.yaml`` for ``folder/topology.yaml``."""
    p = Path(topology_path)
    return p.with_name(p.stem + ".nodes.yaml")


def _strings(value: Any, where: str, source: str) -> tuple[str, ...]:
    if isinstance(value, str):
        return (value,)
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return tuple(value)
    raise InputError(f"{where}: expected a list of endpoints", Location(source))


def read_nodes_file(path: Path | str) -> NodesFile:
    """Read a nodes file (an absent file reads as empty).

    Raises:
        InputError: for a malformed file, naming it.
    """
    import yaml

    p = Path(path)
    if not p.exists():
        return NodesFile()
    source = str(p)
    try:
        text = read_text(p, what="nodes file")
        raw = yaml.load(text, Loader=YamlLoader) or {}
    except yaml.YAMLError as exc:
        raise yaml_error(exc, source, text) from None
    if not isinstance(raw, dict):
        raise InputError("a nodes file is a mapping with 'nodes'", Location(source, 1, 1))
    nodes: dict[str, NodeConfig] = {}
    for name, entry in (raw.get("nodes") or {}).items():
        entry = entry or {}
        if not isinstance(entry, dict):
            raise InputError(f"nodes.{name}: expected a mapping", Location(source))
        unknown = set(entry) - {"mode", "listen", "connect", "tls", "auth"}
        if unknown:
            raise InputError(f"nodes.{name}: unknown key {sorted(unknown)[0]!r}", Location(source))
        mode = entry.get("mode", "peer")
        if mode not in ("peer", "client", "router"):
            raise InputError(
                f"nodes.{name}.mode: {mode!r} is not peer, client or router", Location(source)
            )
        listen = tuple(
            parse_endpoint(e, option=f"nodes.{name}.listen")
            for e in _strings(entry.get("listen", []), f"nodes.{name}.listen", source)
        )
        connect = _strings(entry.get("connect", []), f"nodes.{name}.connect", source)
        folder = p.parent
        tls = _read_tls(entry.get("tls"), f"nodes.{name}.tls", folder, source)
        auth = _read_auth(entry.get("auth"), f"nodes.{name}.auth", folder, source)
        config = NodeConfig(str(name), mode, listen, connect, tls=tls, auth=auth)
        problem = _tls_listen_problem(config, f"nodes.{name}.listen", f"nodes.{name}.tls")
        if problem:
            raise InputError(problem, Location(source))
        nodes[str(name)] = config
    offline: dict[str, OfflinePolicy] = {}
    for conn, policy in (raw.get("offline") or {}).items():
        if policy not in ("buffer", "drop"):
            raise InputError(
                f"offline.{conn}: {policy!r} is not 'buffer' or 'drop'", Location(source)
            )
        offline[str(conn)] = policy
    return NodesFile(nodes, offline)


def zenoh_config(node: NodeConfig) -> Any:
    """The explicit :class:`zenoh.Config` of ``node`` (never Zenoh's default)."""
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(node.mode))
    conf.insert_json5("listen/endpoints", json.dumps(list(node.listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(node.connect)))
    conf.insert_json5("scouting/multicast/enabled", json.dumps(node.multicast))
    conf.insert_json5("scouting/gossip/enabled", json.dumps(node.gossip))
    problem = _tls_listen_problem(node, f"node {node.name}", f"nodes.{node.name}.tls")
    if problem:
        raise InputError(problem + " (in the nodes file)")
    if node.tls is not None:
        for key, value in _tls_settings(node.tls).items():
            conf.insert_json5(f"transport/link/tls/{key}", json.dumps(value))
    auth = node.auth
    if auth is not None:
        if auth.user is not None:
            password = auth.password
            if password is None and auth.password_file is not None:
                password = _read_password(auth.password_file)
            if password is None:
                raise InputError(f"node {node.name}: auth.user {auth.user!r} has no password")
            conf.insert_json5("transport/auth/usrpwd/user", json.dumps(auth.user))
            conf.insert_json5("transport/auth/usrpwd/password", json.dumps(password))
        if auth.dictionary_file is not None:
            conf.insert_json5(
                "transport/auth/usrpwd/dictionary_file", json.dumps(str(auth.dictionary_file))
            )
    return conf


_TLS_FILES = (
    "root_ca_certificate",
    "listen_certificate",
    "listen_private_key",
    "connect_certificate",
    "connect_private_key",
)
_TLS_FLAGS = ("enable_mtls", "verify_name_on_connect")
_TLS_PAIRS = (
    ("listen_certificate", "listen_private_key"),
    ("connect_certificate", "connect_private_key"),
)


def _tls_settings(tls: TlsConfig) -> dict[str, str | bool]:
    """The keys of ``transport/link/tls`` that ``tls`` sets (paths as text)."""
    settings: dict[str, str | bool] = {}
    for key in _TLS_FILES:
        path: Path | None = getattr(tls, key)
        if path is not None:
            settings[key] = str(path)
    for key in _TLS_FLAGS:
        flag: bool | None = getattr(tls, key)
        if flag is not None:
            settings[key] = flag
    return settings


def _tls_listen_problem(node: NodeConfig, where: str, tls_where: str) -> str | None:
    """What is wrong with a ``tls/`` or ``quic/`` listen endpoint of ``node`` without its
    certificate, or ``None``."""
    has_certificate = node.tls is not None and node.tls.listen_certificate is not None
    for endpoint in node.listen:
        if endpoint.split("/", 1)[0] in _TLS_SCHEMES and not has_certificate:
            return (
                f"{where}: {endpoint} needs {tls_where}.listen_certificate and listen_private_key"
            )
    return None


def _mapping(value: Any, where: str, source: str) -> dict[str, Any] | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        raise InputError(f"{where}: expected a mapping", Location(source))
    for key in value:
        if not isinstance(key, str):
            raise InputError(f"{where}: unknown key {key!r}", Location(source))
    return value


def _unknown(raw: dict[str, Any], known: Sequence[str], where: str, source: str) -> None:
    unknown = sorted(set(raw) - set(known))
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r}", Location(source))


def _file(value: Any, where: str, folder: Path, source: str) -> Path:
    """The regular, readable file ``value`` names (relative to ``folder``), as an absolute path."""
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"{where}: expected a file path, not {value!r}", Location(source))
    path = (folder / value).absolute()
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise InputError(f"{where}: {path}: no such file", Location(source)) from None
    except OSError as exc:
        raise InputError(
            f"{where}: {path}: cannot open it: {exc.strerror or exc}", Location(source)
        ) from None
    if not stat.S_ISREG(mode):
        raise InputError(f"{where}: {path}: not a regular file", Location(source))
    if not os.access(path, os.R_OK):
        raise InputError(f"{where}: {path}: cannot read it", Location(source))
    return path


def _read_tls(value: Any, where: str, folder: Path, source: str) -> TlsConfig | None:
    raw = _mapping(value, where, source)
    if raw is None:
        return None
    _unknown(raw, (*_TLS_FILES, *_TLS_FLAGS), where, source)
    for first, second in _TLS_PAIRS:
        for have, need in ((first, second), (second, first)):
            if have in raw and need not in raw:
                raise InputError(f"{where}.{have} needs {where}.{need}", Location(source))
    files = {k: _file(raw[k], f"{where}.{k}", folder, source) for k in _TLS_FILES if k in raw}
    flags: dict[str, bool] = {}
    for key in _TLS_FLAGS:
        if key in raw:
            if not isinstance(raw[key], bool):
                raise InputError(
                    f"{where}.{key}: expected true or false, not {raw[key]!r}", Location(source)
                )
            flags[key] = raw[key]
    if flags.get("enable_mtls") and "root_ca_certificate" not in files:
        raise InputError(
            f"{where}.enable_mtls needs {where}.root_ca_certificate "
            "(the authority that signed the other nodes' certificates)",
            Location(source),
        )
    return TlsConfig(
        root_ca_certificate=files.get("root_ca_certificate"),
        listen_certificate=files.get("listen_certificate"),
        listen_private_key=files.get("listen_private_key"),
        connect_certificate=files.get("connect_certificate"),
        connect_private_key=files.get("connect_private_key"),
        enable_mtls=flags.get("enable_mtls"),
        verify_name_on_connect=flags.get("verify_name_on_connect"),
    )


def _read_password(path: Path) -> str:
    """The first line of the password file ``path``.

    Raises:
        InputError: if it is missing, not a regular file, too large, not UTF-8 or its first line
            is empty.
    """
    try:
        data = read_limited(path, PASSWORD_LIMIT)
    except FileRefusedError as exc:
        raise InputError(f"{path}: {exc.reason}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text") from None
    password = text.split("\n", 1)[0].removesuffix("\r")
    if not password:
        raise InputError(f"{path}: its first line (the password) is empty")
    return password


def _read_auth(value: Any, where: str, folder: Path, source: str) -> AuthConfig | None:
    raw = _mapping(value, where, source)
    if raw is None:
        return None
    if "password" in raw:
        raise InputError(
            f"{where}.password: a password is never written in the nodes file; "
            f"use {where}.password_file (a file whose first line is the password)",
            Location(source),
        )
    _unknown(raw, ("user", "password_file", "dictionary_file"), where, source)
    for have, need in (("user", "password_file"), ("password_file", "user")):
        if have in raw and need not in raw:
            raise InputError(f"{where}.{have} needs {where}.{need}", Location(source))
    user = raw.get("user")
    if "user" in raw and (not isinstance(user, str) or not user or any(c in user for c in ":\r\n")):
        raise InputError(
            f"{where}.user: expected a user name (text without ':'), not {user!r}",
            Location(source),
        )
    password_file: Path | None = None
    password: str | None = None
    if "password_file" in raw:
        password_file = _file(raw["password_file"], f"{where}.password_file", folder, source)
        try:
            password = _read_password(password_file)
        except InputError as exc:
            raise InputError(f"{where}.password_file: {exc.message}", Location(source)) from None
    dictionary_file = None
    if "dictionary_file" in raw:
        dictionary_file = _file(raw["dictionary_file"], f"{where}.dictionary_file", folder, source)
    return AuthConfig(user, password_file, dictionary_file, password)


def with_command_line(
    node: NodeConfig,
    *,
    mode: str | None = None,
    listen: Sequence[str] = (),
    connect: Sequence[str] = (),
    multicast: bool = False,
    timeout: float | None = None,
    wait: float | None = None,
) -> NodeConfig:
    """``node`` with what the command line says instead (lists given replace the file's)."""
    changes: dict[str, Any] = {}
    if mode is not None:
        changes["mode"] = mode
    if listen:
        changes["listen"] = tuple(parse_endpoint(e, option="--zenoh-listen") for e in listen)
    if connect:
        changes["connect"] = tuple(parse_endpoint(e, option="--zenoh-connect") for e in connect)
    if multicast:
        changes["multicast"] = True
    if timeout is not None:
        changes["timeout"] = timeout
    if wait is not None:
        changes["wait"] = wait
    return replace(node, **changes)
