"""Zenoh's own TLS and user-password authentication, set in the nodes file: what it reads, what it
refuses, and real sessions over loopback (explicit configurations, multicast scouting off)."""

from __future__ import annotations

import json
import queue
import shutil
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
import zenoh

from fprimepy.errors import InputError, Location
from fprimepy.transport.config import (
    PASSWORD_LIMIT,
    AuthConfig,
    NodeConfig,
    TlsConfig,
    read_nodes_file,
    with_command_line,
    zenoh_config,
)
from tests.transport.conftest import free_port

KEY = "fprimepy/test/security"


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def _nodes(folder: Path, text: str) -> Path:
    return _write(folder / "t.nodes.yaml", text)


def _refused(path: Path, message: str) -> InputError:
    """The error reading ``path`` raises: its message is exactly ``message``, at the file."""
    with pytest.raises(InputError) as caught:
        read_nodes_file(path)
    assert caught.value.message == message
    assert caught.value.location == Location(str(path))
    return caught.value


# --- what the nodes file says ------------------------------------------------------------------


GOOD = """\
nodes:
  ground:
    listen: [tls/127.0.0.1:7447]
    tls:
      root_ca_certificate: certs/ca.pem
      listen_certificate: certs/ground.pem
      listen_private_key: certs/ground.key
      enable_mtls: false
      verify_name_on_connect: true
    auth: {dictionary_file: secrets/users.txt}
  rescap:
    connect: [ground]
    tls:
      root_ca_certificate: certs/ca.pem
      connect_certificate: certs/rescap.pem
      connect_private_key: certs/rescap.key
    auth: {user: rescap, password_file: secrets/rescap.password}
"""


def _good_files(folder: Path) -> None:
    for name in ("ca.pem", "ground.pem", "ground.key", "rescap.pem", "rescap.key"):
        _write(folder / "certs" / name, "not checked here\n")
    _write(folder / "secrets" / "users.txt", "rescap:s3cret word\n")
    _write(folder / "secrets" / "rescap.password", "s3cret word\r\nignored second line\n")


def test_tls_and_auth_read_into_the_node_config_relative_to_the_nodes_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _good_files(tmp_path)
    path = _nodes(tmp_path, GOOD)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")  # paths are the nodes file's, not the cwd's
    nodes = read_nodes_file(path)
    certs, secrets = tmp_path / "certs", tmp_path / "secrets"
    ground, rescap = nodes.node("ground"), nodes.node("rescap")
    assert ground.tls == TlsConfig(
        root_ca_certificate=certs / "ca.pem",
        listen_certificate=certs / "ground.pem",
        listen_private_key=certs / "ground.key",
        enable_mtls=False,
        verify_name_on_connect=True,
    )
    assert ground.auth == AuthConfig(dictionary_file=secrets / "users.txt")
    assert rescap.connect == ("tls/127.0.0.1:7447",)
    assert rescap.tls == TlsConfig(
        root_ca_certificate=certs / "ca.pem",
        connect_certificate=certs / "rescap.pem",
        connect_private_key=certs / "rescap.key",
    )
    assert rescap.auth == AuthConfig(
        user="rescap", password_file=secrets / "rescap.password", password="s3cret word"
    )
    assert "s3cret" not in repr(rescap)

    conf = zenoh_config(ground)
    tls = json.loads(conf.get_json("transport/link/tls"))
    assert tls["root_ca_certificate"] == str(certs / "ca.pem")
    assert tls["listen_certificate"] == str(certs / "ground.pem")
    assert tls["listen_private_key"] == str(certs / "ground.key")
    assert (tls["enable_mtls"], tls["verify_name_on_connect"]) == (False, True)
    assert json.loads(conf.get_json("transport/auth/usrpwd/dictionary_file")) == str(
        secrets / "users.txt"
    )
    assert json.loads(conf.get_json("scouting/multicast/enabled")) is False
    assert json.loads(conf.get_json("scouting/gossip/enabled")) is False
    usrpwd = json.loads(zenoh_config(rescap).get_json("transport/auth/usrpwd"))
    assert (usrpwd["user"], usrpwd["password"]) == ("rescap", "s3cret word")


def test_a_node_without_tls_or_auth_sets_none_of_it() -> None:
    conf = zenoh_config(NodeConfig("plain", listen=("tcp/127.0.0.1:7447",)))
    tls = json.loads(conf.get_json("transport/link/tls"))
    assert tls["root_ca_certificate"] is None
    assert tls["listen_certificate"] is None
    usrpwd = json.loads(conf.get_json("transport/auth/usrpwd"))
    assert (usrpwd["user"], usrpwd["password"], usrpwd["dictionary_file"]) == (None, None, None)


def test_a_password_written_in_the_nodes_file_is_refused(tmp_path: Path) -> None:
    path = _nodes(tmp_path, "nodes:\n  a:\n    auth: {user: alice, password: hunter2}\n")
    error = _refused(
        path,
        "nodes.a.auth.password: a password is never written in the nodes file; "
        "use nodes.a.auth.password_file (a file whose first line is the password)",
    )
    assert "hunter2" not in error.context()  # the password is not echoed back


def test_a_missing_file_is_refused_naming_the_key_and_the_path(tmp_path: Path) -> None:
    path = _nodes(tmp_path, "nodes:\n  a:\n    tls: {root_ca_certificate: certs/ca.pem}\n")
    _refused(
        path, f"nodes.a.tls.root_ca_certificate: {tmp_path / 'certs' / 'ca.pem'}: no such file"
    )
    path = _nodes(tmp_path, "nodes:\n  a:\n    auth: {user: alice, password_file: pw.txt}\n")
    _refused(path, f"nodes.a.auth.password_file: {tmp_path / 'pw.txt'}: no such file")
    (tmp_path / "users").mkdir()
    path = _nodes(tmp_path, "nodes:\n  a:\n    auth: {dictionary_file: users}\n")
    _refused(path, f"nodes.a.auth.dictionary_file: {tmp_path / 'users'}: not a regular file")


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("tls: {root_ca: ca.pem}", "nodes.a.tls: unknown key 'root_ca'"),
        ("auth: {user: alice, passwd_file: pw.txt}", "nodes.a.auth: unknown key 'passwd_file'"),
        ("tls: [ca.pem]", "nodes.a.tls: expected a mapping"),
        ("auth: alice", "nodes.a.auth: expected a mapping"),
        ("tls: {enable_mtls: 'yes'}", "nodes.a.tls.enable_mtls: expected true or false, not 'yes'"),
        (
            "tls: {root_ca_certificate: 7}",
            "nodes.a.tls.root_ca_certificate: expected a file path, not 7",
        ),
        (
            "tls: {listen_certificate: ca.pem}",
            "nodes.a.tls.listen_certificate needs nodes.a.tls.listen_private_key",
        ),
        (
            "tls: {connect_private_key: ca.pem}",
            "nodes.a.tls.connect_private_key needs nodes.a.tls.connect_certificate",
        ),
        (
            "tls: {enable_mtls: true}",
            "nodes.a.tls.enable_mtls needs nodes.a.tls.root_ca_certificate "
            "(the authority that signed the other nodes' certificates)",
        ),
        ("auth: {user: alice}", "nodes.a.auth.user needs nodes.a.auth.password_file"),
        ("auth: {password_file: pw.txt}", "nodes.a.auth.password_file needs nodes.a.auth.user"),
        (
            "auth: {user: 'al:ice', password_file: pw.txt}",
            "nodes.a.auth.user: expected a user name (text without ':'), not 'al:ice'",
        ),
        (
            "listen: [tls/127.0.0.1:7447]",
            "nodes.a.listen: tls/127.0.0.1:7447 needs nodes.a.tls.listen_certificate and "
            "listen_private_key",
        ),
        (
            "{listen: [quic/127.0.0.1:7447], tls: {root_ca_certificate: ca.pem}}",
            "nodes.a.listen: quic/127.0.0.1:7447 needs nodes.a.tls.listen_certificate and "
            "listen_private_key",
        ),
    ],
)
def test_a_bad_tls_or_auth_entry_names_the_key(tmp_path: Path, entry: str, message: str) -> None:
    _write(tmp_path / "ca.pem", "x\n")
    _write(tmp_path / "pw.txt", "secret\n")
    body = entry if entry.startswith("{") else "{" + entry + "}"
    _refused(_nodes(tmp_path, f"nodes:\n  a: {body}\n"), message)


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (b"", "its first line (the password) is empty"),
        (b"\nsecret\n", "its first line (the password) is empty"),
        (b"\xff\xfe\n", "not UTF-8 text"),
        (
            b"x" * (PASSWORD_LIMIT + 1),
            f"{PASSWORD_LIMIT + 1} bytes, more than the limit of {PASSWORD_LIMIT} bytes (4 KiB)",
        ),
    ],
)
def test_a_password_file_that_gives_no_password_is_refused(
    tmp_path: Path, content: bytes, reason: str
) -> None:
    (tmp_path / "pw.txt").write_bytes(content)
    path = _nodes(tmp_path, "nodes:\n  a:\n    auth: {user: alice, password_file: pw.txt}\n")
    _refused(path, f"nodes.a.auth.password_file: {tmp_path / 'pw.txt'}: {reason}")


def test_a_tls_listen_endpoint_from_the_command_line_needs_the_certificate_too() -> None:
    node = with_command_line(NodeConfig("a"), listen=["tls/127.0.0.1:7447"])
    with pytest.raises(InputError) as caught:
        zenoh_config(node)
    assert caught.value.message == (
        "node a: tls/127.0.0.1:7447 needs nodes.a.tls.listen_certificate and listen_private_key"
        " (in the nodes file)"
    )


# --- real sessions over loopback -----------------------------------------------------------------


def _openssl(folder: Path, *args: str) -> None:
    openssl = shutil.which("openssl")
    assert openssl is not None
    done = subprocess.run(
        [openssl, *args], cwd=folder, capture_output=True, text=True, timeout=30, check=False
    )
    assert done.returncode == 0, f"openssl {' '.join(args)}:\n{done.stderr}"


def _key_and_request(folder: Path, name: str, subject: str) -> None:
    _openssl(
        folder,
        *("req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"),
        *("-keyout", f"{name}.key", "-out", f"{name}.csr", "-subj", subject),
    )


def _authority(folder: Path, name: str) -> None:
    _openssl(
        folder,
        *("req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"),
        *("-keyout", f"{name}.key", "-out", f"{name}.pem", "-days", "2"),
        *("-subj", f"/CN=fprimepy throwaway {name}"),
    )


@pytest.fixture(scope="module")
def pki(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A throwaway authority ``ca.pem``, ``server.pem``/``server.key`` it signed for 127.0.0.1 and
    localhost, and an unrelated authority ``other-ca.pem``."""
    if shutil.which("openssl") is None:
        pytest.skip("the openssl command is not installed: no certificates to test TLS with")
    folder = tmp_path_factory.mktemp("pki")
    _authority(folder, "ca")
    _authority(folder, "other-ca")
    _key_and_request(folder, "server", "/CN=localhost")
    _write(folder / "server.ext", "subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    _openssl(
        folder,
        *("x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key"),
        *("-set_serial", "1", "-days", "2", "-extfile", "server.ext", "-out", "server.pem"),
    )
    return folder


def _received(listener: NodeConfig, connector: NodeConfig, within: float) -> list[str]:
    """What a subscriber on ``connector``'s session receives of the puts made on ``listener``'s
    session, one every 50 ms until the first arrives or ``within`` seconds have passed."""
    got: queue.Queue[str] = queue.Queue()
    sessions: list[Any] = []
    declared: list[Any] = []
    try:
        sessions.append(zenoh.open(zenoh_config(listener)))
        sessions.append(zenoh.open(zenoh_config(connector)))
        declared.append(
            sessions[1].declare_subscriber(KEY, lambda s: got.put(s.payload.to_string()))
        )
        deadline = time.monotonic() + within
        while time.monotonic() < deadline:
            sessions[0].put(KEY, "hello")
            try:
                return [got.get(timeout=0.05)]
            except queue.Empty:
                continue
        return []
    finally:
        for subscriber in declared:
            subscriber.undeclare()
        for session in reversed(sessions):
            session.close()


def _pair(tmp_path: Path, listener: str, connector: str) -> tuple[NodeConfig, NodeConfig]:
    """Nodes ``a`` and ``b`` of a nodes file whose entries are ``listener`` (``HOST_PORT`` in it
    replaced by a free loopback port) and ``connector``."""
    text = f"nodes:\n  a: {listener}\n  b: {connector}\n"
    text = text.replace("HOST_PORT", f"127.0.0.1:{free_port()}")
    nodes = read_nodes_file(_nodes(tmp_path, text))
    return nodes.node("a"), nodes.node("b")


def _tls_listener(pki: Path) -> str:
    certificate, key = pki / "server.pem", pki / "server.key"
    return (
        "{listen: [tls/HOST_PORT], "
        f"tls: {{listen_certificate: '{certificate}', listen_private_key: '{key}'}}}}"
    )


def test_a_put_crosses_a_tls_link_checked_against_the_root_ca(tmp_path: Path, pki: Path) -> None:
    a, b = _pair(
        tmp_path,
        _tls_listener(pki),
        f"{{connect: [a], tls: {{root_ca_certificate: '{pki / 'ca.pem'}'}}}}",
    )
    assert a.listen[0].startswith("tls/127.0.0.1:")
    assert b.connect == a.listen
    assert _received(a, b, within=10.0) == ["hello"]


def test_a_node_without_the_right_root_ca_receives_nothing(tmp_path: Path, pki: Path) -> None:
    a, b = _pair(
        tmp_path,
        _tls_listener(pki),
        f"{{connect: [a], tls: {{root_ca_certificate: '{pki / 'other-ca.pem'}'}}}}",
    )
    assert _received(a, b, within=2.0) == []


def _users(tmp_path: Path, password: str) -> tuple[NodeConfig, NodeConfig]:
    _write(tmp_path / "users.txt", "alice:secret\n")
    _write(tmp_path / "alice.password", password + "\n")
    return _pair(
        tmp_path,
        "{listen: [tcp/HOST_PORT], auth: {dictionary_file: users.txt}}",
        "{connect: [a], auth: {user: alice, password_file: alice.password}}",
    )


def test_a_user_with_the_right_password_receives_the_messages(tmp_path: Path) -> None:
    a, b = _users(tmp_path, "secret")
    assert _received(a, b, within=10.0) == ["hello"]


def test_a_user_with_the_wrong_password_receives_nothing(tmp_path: Path) -> None:
    a, b = _users(tmp_path, "not the secret")
    assert _received(a, b, within=2.0) == []
