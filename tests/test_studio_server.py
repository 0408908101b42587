"""The studio's server (issue 16): only its own page and drawings, only with the token,
only on 127.0.0.1, nothing oversized; and the WebSocket that edits the session.

In-process through Starlette's test client; the real server, bound and stopped with Ctrl-C,
is tested in test_studio_browser.py."""

from __future__ import annotations

import json

import pytest
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from helpers import FIXTURES
from svgshade.apps.studio import Session
from svgshade.apps.studio_server import MAX_REQUEST_BYTES, make_app

TOKEN = "test-token-0123456789abcdef"
PORT = 8999
HOST = {"host": f"127.0.0.1:{PORT}"}


@pytest.fixture
def client(tmp_path):
    drawing = tmp_path / "snowman.svg"
    drawing.write_bytes((FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg").read_bytes())
    app = make_app(Session.open(drawing), TOKEN, PORT)
    with TestClient(app, base_url=f"http://127.0.0.1:{PORT}") as test_client:
        yield test_client


def test_every_request_needs_the_token(client):
    for path in ("/", "/page/studio.js", "/page/studio.css", "/frame/1.svg"):
        assert client.get(path).status_code == 403
        assert client.get(path, params={"token": "wrong"}).status_code == 403
        assert client.get(path, params={"token": TOKEN}).status_code == 200
    assert client.get("/frame/1.svg", headers={"X-Svgshade-Token": TOKEN}).status_code == 200
    with pytest.raises(WebSocketDisconnect) as closed, client.websocket_connect("/live", headers=HOST):
        pass
    assert closed.value.code == 1008


def test_only_its_own_files_are_served(client):
    token = {"token": TOKEN}
    refused = [
        "/page/../../pyproject.toml", "/page/..%2F..%2Fpyproject.toml", "/page/index.html", "/page/%2Fetc%2Fpasswd",
        "/frame/0.svg", "/frame/2.svg", "/frame/..%2Fsnowman.svg", "/etc/passwd",
    ]  # fmt: skip
    for path in refused:
        response = client.get(path, params=token)
        assert response.status_code == 404, path
        assert "svgshade" not in response.text  # nothing of a file leaks into the refusal
    page = client.get("/", params=token)
    assert TOKEN in page.text
    policy = page.headers["content-security-policy"]
    assert "default-src 'none'" in policy
    assert "script-src 'self'" in policy
    drawing = client.get("/frame/1.svg", params=token)
    assert drawing.headers["content-type"] == "image/svg+xml"
    assert "script-src" not in drawing.headers["content-security-policy"]  # default-src 'none': no scripts


def test_a_host_other_than_the_loopback_is_refused(client):
    for host in ("evil.example", f"evil.example:{PORT}", "127.0.0.1:80", f"192.168.1.5:{PORT}"):
        assert client.get("/", params={"token": TOKEN}, headers={"Host": host}).status_code == 400
    assert client.get("/", params={"token": TOKEN}, headers={"Host": f"localhost:{PORT}"}).status_code == 200


def test_oversized_requests_are_refused(client):
    big = b"x" * (MAX_REQUEST_BYTES + 1)
    assert client.post("/", params={"token": TOKEN}, content=big).status_code == 413
    with client.websocket_connect(f"/live?token={TOKEN}", headers=HOST) as live:
        live.send_text(json.dumps({"op": "hello", "pad": "x" * MAX_REQUEST_BYTES}))
        with pytest.raises(WebSocketDisconnect) as closed:
            live.receive_text()
    assert closed.value.code == 1009


def test_the_websocket_edits_the_session(client):
    with client.websocket_connect(f"/live?token={TOKEN}", headers=HOST) as live:

        def ask(**message):
            live.send_json(message)
            return live.receive_json()

        hello = ask(id=1, op="hello")
        assert hello["id"] == 1
        assert hello["ok"]
        assert hello["session"]["frames"] == 1
        assert hello["view"]["shades"] == []
        added = ask(id=2, op="add", frame=1, kind="seed", points=[[120, 60]])
        assert added["ok"]
        assert added["name"] == "shade-1"
        (shade,) = added["view"]["shades"]
        assert shade["d"].startswith("M")
        assert shade["status"] == "seeded"
        relit = ask(id=3, op="light", frame=1, light={"sun": {"azimuth": 315, "elevation": 30}})
        assert relit["view"]["light"] == {"sun": {"azimuth": 315.0, "elevation": 30.0}}
        assert relit["view"]["shades"][0]["d"] != shade["d"]
        assert "session" not in relit  # the live path carries the view only
        wrong = ask(id=4, op="add", frame=1, kind="seed", points=[[5, 5]])
        assert not wrong["ok"]
        assert wrong["at"] == [5, 5]
        assert wrong["error"].endswith(
            "seed (5, 5) is not inside a closed area (it is on the background, or the area around it is open)"
        )
        assert ask(id=5, op="nonsense")["error"].startswith("not a studio message")
        assert hello["session"]["cast_shadows"] is False
        cast = ask(id=6, op="cast", frame=1, on=True)
        assert cast["ok"]
        assert cast["session"]["cast_shadows"] is True
        assert ask(id=7, op="cast", frame=1, on="no")["error"].startswith("not a studio message")
        assert hello["session"]["creases"] is False
        assert ask(id=61, op="creases", frame=1, on=True)["session"]["creases"] is True
        assert ask(id=62, op="creases", frame=1, on=1)["error"].startswith("not a studio message")
        assert ask(id=63, op="creases", frame=1, on=False)["session"]["creases"] is False
        assert hello["session"]["parts"] is False
        assert ask(id=67, op="parts", frame=1, on=True)["session"]["parts"] is True
        assert ask(id=68, op="parts", frame=1, on="yes")["error"].startswith("not a studio message")
        # Safe mode takes a boolean too: the string "false" once turned it on (any truthy value did).
        assert ask(id=64, op="safe", frame=1, on="false")["error"].startswith("not a studio message")
        assert ask(id=65, op="safe", frame=1, on=True)["session"]["safe_mode"] is True
        assert ask(id=66, op="safe", frame=1, on=False)["session"]["safe_mode"] is False
        assert hello["session"]["palette"] is True  # palette paint, the default
        plain = ask(id=80, op="palette", frame=1, on=False)
        assert plain["session"]["palette"] is False
        assert plain["view"]["shades"][0]["pieces"] == []
        painted = ask(id=8, op="palette", frame=1, on=True)
        assert painted["session"]["palette"] is True
        (piece,) = painted["view"]["shades"][0]["pieces"]
        assert piece["tone"] == "shadow"
        assert piece["d"].startswith("M")
        recoloured = ask(id=9, op="palette", frame=1, paint=piece["base"], tone="shadow", colour="#123456")
        assert [p["colour"] for p in recoloured["view"]["shades"][0]["pieces"]] == ["#123456"]
        for wrong in ({"on": "yes"}, {"paint": "red", "tone": "shadow", "colour": "#123456"},
                      {"paint": piece["base"], "tone": "glow", "colour": "#123456"},
                      {"paint": piece["base"], "tone": "shadow", "colour": "#12345"}):  # fmt: skip
            assert ask(id=10, op="palette", frame=1, **wrong)["error"].startswith("not a studio message")
        assert [p["colour"] for p in ask(id=11, op="view", frame=1)["view"]["shades"][0]["pieces"]] == ["#123456"]
        live.send_text("[1, 2")
        assert live.receive_json()["error"].startswith("not a studio message")


def test_a_port_in_use_is_one_line(tmp_path, run):
    import socket

    drawing = tmp_path / "snowman.svg"
    drawing.write_bytes((FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg").read_bytes())
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen(1)
        port = taken.getsockname()[1]
        code, out, err = run("studio", drawing, "--port", port, "--no-browser")
    assert code == 1
    assert err == f"svgshade: error: --port: cannot listen on 127.0.0.1:{port}: Address already in use\n"
    assert out == ""
    assert not (tmp_path / "snowman.job.yaml").exists()


def test_a_missing_drawing_is_one_line(tmp_path, run):
    code, out, err = run("studio", tmp_path / "nope.svg", "--no-browser")
    assert (code, out) == (1, "")
    assert err == f"svgshade: error: {tmp_path / 'nope.svg'}: no such file\n"


@pytest.mark.parametrize(
    "text",
    [
        '{"op": "view", "frame": Infinity}',
        '{"op": "view", "frame": 1e400}',
        '{"op": "view", "frame": 2.5}',
        '{"op": "add", "frame": 1, "kind": "seed", "points": [[120]]}',
        '{"op": "add", "frame": 1, "kind": "seed", "points": [[120, NaN]]}',
        '{"op": "add", "frame": 1, "kind": "seed", "points": "120,60"}',
        '{"op": "view", "frame": ' + "9" * 5000 + "}",
        "[" * 20_000 + "]" * 20_000,
    ],
    ids=["infinity", "1e400", "fraction", "one-number", "nan", "text-points", "5000-digits", "deep"],
)
def test_a_malformed_message_gets_an_error_reply_and_the_socket_stays(client, text):
    with client.websocket_connect(f"/live?token={TOKEN}", headers=HOST) as live:
        live.send_text(text)
        reply = live.receive_json()
        assert reply["ok"] is False
        assert reply["error"].startswith("not a studio message")
        live.send_json({"id": 9, "op": "hello"})  # still open, and still answering
        assert live.receive_json()["ok"]


def test_a_binary_message_gets_an_error_reply_and_the_socket_stays(client):
    with client.websocket_connect(f"/live?token={TOKEN}", headers=HOST) as live:
        live.send_bytes(b"\x00\x01")
        assert live.receive_json()["error"] == "not a studio message: binary"
        live.send_json({"id": 9, "op": "hello"})
        assert live.receive_json()["ok"]


def test_a_frame_number_of_5000_digits_in_a_url_is_not_found(client):
    response = client.get(f"/frame/{'9' * 5000}.svg", params={"token": TOKEN}, headers=HOST)
    assert response.status_code == 404


def test_a_drawing_opened_in_a_tab_of_its_own_is_sandboxed(client):
    """Its policy runs and fetches nothing, and sandboxes it: a refresh in a foreignObject
    cannot navigate the tab out of the studio."""
    response = client.get("/frame/1.svg", params={"token": TOKEN}, headers=HOST)
    assert response.status_code == 200
    policy = [p.strip() for p in response.headers["content-security-policy"].split(";")]
    assert "sandbox" in policy
    assert "default-src 'none'" in policy


def test_the_browser_is_handed_a_private_file_not_the_token():
    """The token never goes on the browser's command line (readable by any local user with
    ps): the browser opens a file only this user can read, which sends it on to the page."""
    import stat

    from svgshade_cli.studio import redirect_file

    url = f"http://127.0.0.1:{PORT}/?token={TOKEN}"
    path = redirect_file(url)
    try:
        assert TOKEN not in path.as_uri()
        assert stat.S_IMODE(path.stat().st_mode) == 0o600
        assert stat.S_IMODE(path.parent.stat().st_mode) == 0o700
        assert f'content="0;url={url}"' in path.read_text()
    finally:
        path.unlink()
        path.parent.rmdir()
