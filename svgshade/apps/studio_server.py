"""The studio's web server: its page, the drawings of its frames, and one
WebSocket through which the page edits the session and hears every shade back.

Starlette on uvicorn, bound to 127.0.0.1 only. Every request presents the session's random
token (``?token=``, or the ``X-Svgshade-Token`` header) or is refused with 403; a request
for anything but the page's own files, a frame's drawing or the WebSocket is 404, so no path
reaches the disk. A request with a body over :data:`MAX_REQUEST_BYTES`, or a WebSocket
message over it, is refused (413, or closed with 1009). The Host header must name the
loopback address the server listens on, so a page elsewhere cannot reach it through a DNS
name rebound to 127.0.0.1.

The page and its script come from ``svgshade/data/studio``: plain HTML, CSS and JavaScript,
no build step, nothing fetched from elsewhere (its Content-Security-Policy says so). A
frame's drawing is served as an image (``<image>`` in the page's SVG), under a policy that
runs nothing: the page never puts a document's markup in its own DOM.
"""

from __future__ import annotations

import asyncio
import json
import secrets
import threading
from collections.abc import Awaitable, Callable, MutableMapping
from dataclasses import dataclass
from importlib import resources
from typing import Any
from urllib.parse import parse_qs

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import PlainTextResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from ..animation.job import ShadeJob
from ..drawing import Point
from ..errors import InputError
from ..io.safexml import parse_json
from ..light import light_of_spec, light_spec
from ..paint import HEX_COLOUR, Paint, tone_paint
from ..shading.tones import TONE_NAMES
from .studio import FrameView, Session

#: The largest request body or WebSocket message the studio takes: a message is one edit.
MAX_REQUEST_BYTES = 64 * 1024
#: A frame number of more digits than this names no frame (and is never read as one).
MAX_FRAME_DIGITS = 9
TOKEN_HEADER = "x-svgshade-token"
PAGE_FILES = {"studio.js": "text/javascript; charset=utf-8", "studio.css": "text/css; charset=utf-8"}
PAGE_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
#: A drawing may style itself and hold data: images; it runs and fetches nothing, and opened
#: in a tab of its own it is sandboxed: a <meta http-equiv=refresh> in a foreignObject
#: cannot take that tab out of the studio.
DRAWING_POLICY = "default-src 'none'; style-src 'unsafe-inline'; img-src data:; sandbox"

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


def new_token() -> str:
    return secrets.token_urlsafe(24)


def make_app(session: Session, token: str, port: int | None = None) -> ASGIApp:
    """The studio's ASGI app on ``session``. ``port``, when known, is the only one the
    Host header may name."""
    live = _Live(session)

    async def page(request: Request) -> Response:
        html = _page_file("index.html").replace("{{TOKEN}}", token)
        return Response(html, media_type="text/html; charset=utf-8", headers=_headers(PAGE_POLICY))

    async def page_file(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in PAGE_FILES:
            return PlainTextResponse("not found", status_code=404)
        return Response(_page_file(name), media_type=PAGE_FILES[name], headers=_headers(PAGE_POLICY))

    async def drawing(request: Request) -> Response:
        text = request.path_params["number"]
        if not (text.isascii() and text.isdigit() and len(text) <= MAX_FRAME_DIGITS):
            return PlainTextResponse("not found", status_code=404)  # not a frame (nor 5,000 digits read)
        number = int(text)
        try:
            data = await asyncio.to_thread(live.frame_svg, number)
        except InputError:
            return PlainTextResponse("not found", status_code=404)
        return Response(data, media_type="image/svg+xml", headers=_headers(DRAWING_POLICY))

    async def socket(websocket: WebSocket) -> None:
        await _serve(websocket, live)

    app = Starlette(
        routes=[
            Route("/", page),
            Route("/page/{name}", page_file),
            Route("/frame/{number}.svg", drawing),
            WebSocketRoute("/live", socket),
        ]
    )
    return _Guard(app, token, port)


async def _serve(websocket: WebSocket, live: _Live) -> None:
    """One page's socket: each text message answered in turn (:meth:`_Live.answer`); a
    binary one answered with an error, the socket kept; one too big closes it."""
    await websocket.accept()
    try:
        while True:
            message = await websocket.receive()
            if message["type"] == "websocket.disconnect":
                return
            text = message.get("text")
            if text is None:
                await websocket.send_text(json.dumps({"ok": False, "error": "not a studio message: binary"}))
                continue
            if len(text.encode()) > MAX_REQUEST_BYTES:
                await websocket.close(code=1009, reason="message too big")
                return
            reply = await asyncio.to_thread(live.answer, text)
            await websocket.send_text(reply)
    except WebSocketDisconnect:
        return


def _headers(policy: str) -> dict[str, str]:
    return {
        "Content-Security-Policy": policy,
        "X-Content-Type-Options": "nosniff",
        "Referrer-Policy": "no-referrer",
        "Cache-Control": "no-store",
    }


def _page_file(name: str) -> str:
    return (resources.files("svgshade") / "data" / "studio" / name).read_text(encoding="utf-8")


class _Guard:
    """Refuses what the studio never answers, before the app sees it: a missing or wrong
    token (403), a Host that is not this loopback server (400), an oversized body (413)."""

    def __init__(self, app: ASGIApp, token: str, port: int | None) -> None:
        self.app, self.token, self.port = app, token, port

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        given = headers.get(TOKEN_HEADER) or _query_token(scope)
        if not self._host_ok(headers.get("host", "")):
            await self._refuse(scope, receive, send, 400, "this server answers only at 127.0.0.1")
        elif given is None or not secrets.compare_digest(given.encode(), self.token.encode()):
            await self._refuse(scope, receive, send, 403, "the studio's token is missing or wrong")
        elif int(headers.get("content-length") or 0) > MAX_REQUEST_BYTES:
            await self._refuse(scope, receive, send, 413, "request too large")
        else:
            await self.app(scope, receive if scope["type"] == "websocket" else _limited(receive), send)

    def _host_ok(self, host: str) -> bool:
        name, _, port = host.rpartition(":")
        if name not in ("127.0.0.1", "localhost"):
            return False
        return self.port is None or port == str(self.port)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send, status: int, text: str) -> None:
        if scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 1008, "reason": text})
            return
        await PlainTextResponse(text, status_code=status)(scope, receive, send)


def _query_token(scope: Scope) -> str | None:
    values = parse_qs(scope.get("query_string", b"").decode("latin-1")).get("token")
    return values[0] if values else None


def _limited(receive: Receive) -> Receive:
    """``receive`` for a request without a truthful Content-Length (chunked): past
    :data:`MAX_REQUEST_BYTES` of body, the request ends as if the client had gone."""
    seen = 0

    async def limited() -> Message:
        nonlocal seen
        message = await receive()
        if message["type"] == "http.request":
            seen += len(message.get("body", b""))
            if seen > MAX_REQUEST_BYTES:
                return {"type": "http.disconnect"}
        return message

    return limited


# --------------------------------------------------------------------------- the live part


class _Live:
    """The session behind the WebSocket: each message (JSON, one edit or question) gets
    one answer. One message at a time: the session is not shared between threads."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self._lock = threading.Lock()

    def frame_svg(self, number: int) -> bytes:
        with self._lock:
            return self.session.frame_svg(number)

    def answer(self, text: str) -> str:
        try:
            message = parse_json(text)
            if not isinstance(message, dict):
                raise ValueError("a message is a JSON object")
        except RecursionError:
            return json.dumps({"ok": False, "error": "not a studio message: it nests too deep"})
        except ValueError as exc:
            return json.dumps({"ok": False, "error": f"not a studio message: {exc}"})
        with self._lock:
            try:
                reply = self._do(message)
            except InputError as exc:
                reply = {"ok": False, "error": str(exc), "at": (message.get("points") or [None])[0]}
            except (KeyError, TypeError, ValueError, IndexError, OverflowError) as exc:
                reply = {"ok": False, "error": f"not a studio message: {type(exc).__name__}: {exc}"}
        reply["id"] = message.get("id")
        return json.dumps(reply)

    def _do(self, message: dict[str, Any]) -> dict[str, Any]:
        ask = _Ask.of(message)
        handler = getattr(self, f"_op_{ask.op}", None)
        if handler is None and ask.op in BOXES:
            handler = self._op_box
        if handler is None:
            raise ValueError(f"unknown op {ask.op!r}")
        reply: dict[str, Any] = {"ok": True}
        shown = handler(ask, reply)  # the frame to show after it
        if ask.op != "light":  # the live path: the view alone
            reply["session"] = self._summary()
        reply["view"] = _view(self.session.view(shown))
        return reply

    # One method an op: each does its edit and says which frame to show next.

    def _op_hello(self, ask: _Ask, reply: dict[str, Any]) -> int:
        """The page's first message: every frame carried (outside safe mode), so that the
        frame strip shows each frame's state from the start."""
        if not self.session.safe_mode:
            self.session.carried_through(self.session.count)
        return ask.frame

    def _op_view(self, ask: _Ask, reply: dict[str, Any]) -> int:
        return ask.frame

    def _op_add(self, ask: _Ask, reply: dict[str, Any]) -> int:
        kind = ask.message["kind"]
        if kind not in ("seed", "concave", "shadow"):
            raise ValueError(f"unknown kind {kind!r}")
        reply["name"] = self.session.add(ask.frame, kind, ask.points)
        return ask.frame

    def _op_place(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.place(ask.name, ask.frame, ask.points)
        return ask.frame

    def _op_join(self, ask: _Ask, reply: dict[str, Any]) -> int:
        if len(ask.points) != 1:
            raise ValueError("a join is one click")
        self.session.join(ask.name, ask.frame, ask.points[0])
        return ask.frame

    def _op_delete(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.delete(ask.name)
        return ask.frame

    def _op_paint(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.set_paint(ask.name, str(ask.message["color"]), float(ask.message["opacity"]))
        return ask.frame

    def _op_marking(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.set_marking(ask.name, bool(ask.message["on"]))
        return ask.frame

    def _op_light(self, ask: _Ask, reply: dict[str, Any]) -> int:
        """The live path: the shades relit, without the session's summary."""
        self.session.set_light(ask.frame, light_of_spec(ask.message["light"]))
        return ask.frame

    def _op_other_key(self, ask: _Ask, reply: dict[str, Any]) -> int:
        """A further key light moved on this frame: ``index`` (from 0) and its light."""
        index = ask.message["index"]
        if not isinstance(index, int) or isinstance(index, bool):
            raise ValueError(f"a further key light's index is a whole number, got {str(index)[:20]!r}")
        self.session.set_other_key(ask.frame, index, light_of_spec(ask.message["light"]))
        return ask.frame

    def _op_key(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.add_key(ask.frame)
        return ask.frame

    def _op_unkey(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.remove_key(ask.frame)
        return ask.frame

    def _op_box(self, ask: _Ask, reply: dict[str, Any]) -> int:
        """One of the page's boxes (:data:`BOXES`) ticked or not."""
        what, turn = BOXES[ask.op]
        turn(self.session, _switch(ask, what))
        return ask.frame

    def _op_tones(self, ask: _Ask, reply: dict[str, Any]) -> int:
        names = ask.message["tones"]
        if not (isinstance(names, list) and all(isinstance(n, str) for n in names)) or len(names) > len(TONE_NAMES):
            raise ValueError(f"tones are a list of {', '.join(TONE_NAMES)}")
        self.session.set_tones(names)
        return ask.frame

    def _op_palette(self, ask: _Ask, reply: dict[str, Any]) -> int:
        """Palette paint on or off (``on``); or, with ``paint``, ``tone`` and ``colour`` (each
        ``#rrggbb`` but the tone), that tone's colour over that paint, palette paint on."""
        if "paint" in ask.message:
            paint, tone, colour = (ask.message[k] for k in ("paint", "tone", "colour"))
            if not all(isinstance(v, str) for v in (paint, tone, colour)):
                raise ValueError("a palette colour is a paint, a tone and a colour, each a string")
            if not (HEX_COLOUR.fullmatch(paint) and HEX_COLOUR.fullmatch(colour)):
                raise ValueError(f"a paint and its tone's colour are #rrggbb, got {paint[:20]!r} and {colour[:20]!r}")
            if tone not in TONE_NAMES:
                raise ValueError(f"a tone is one of {', '.join(TONE_NAMES)}, got {tone[:20]!r}")
            self.session.set_palette_colour(paint, tone, colour)
            return ask.frame
        self.session.set_palette(_switch(ask, "palette paint"))
        return ask.frame

    def _op_accept(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.accept(ask.frame)
        return min(ask.frame + 1, self.session.count)  # the next frame, carried for approval

    def _op_reject(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.reject(ask.frame)
        return ask.frame

    def _op_accept_rest(self, ask: _Ask, reply: dict[str, Any]) -> int:
        self.session.accept_rest()
        return ask.frame

    def _op_save(self, ask: _Ask, reply: dict[str, Any]) -> int:
        done = self.session.save()
        reply["saved"] = {
            "job": str(self.session.job.source), "outputs": [str(p) for p in done.outputs],
            "report": str(done.report), "lost": done.lost, "uncertain": done.uncertain,
        }  # fmt: skip
        return ask.frame

    def _summary(self) -> dict[str, Any]:
        s = self.session
        states = s.states()
        return {
            "frames": s.count, "viewbox": list(s.viewbox()), "keys": list(s.keys), "safe_mode": s.safe_mode,
            "cast_shadows": s.job.cast is not None, "creases": s.creases, "parts": s.parts,
            "tones": [name for name, _ in s.job.tones.extra],
            "palette": s.job.palette is not None,
            "rim_light": s.job.tones.rim is not None,
            "frontier": s.frontier(), "approved": sorted(s.approved), "rejected": sorted(s.rejected),
            "states": states, "job": s.job.source.name,
            "names": [
                {"name": p.name, "color": p.paint.color, "opacity": p.paint.opacity,
                 "marking": p.marking if isinstance(p, ShadeJob) else None}
                for p in s.specs
            ],
        }  # fmt: skip


def _tone(name: str, d: str, shade: Paint) -> dict[str, Any]:
    """One tone of a shade as the page draws it: over the shade, in the tone's overlay paint."""
    paint = tone_paint(name, shade)
    return {"tone": name, "d": d, "color": paint.color, "opacity": paint.opacity}


@dataclass(frozen=True)
class _Ask:
    """One message from the page: its op, the frame it is about, and its name and points."""

    op: str
    frame: int
    name: str
    points: tuple[Point, ...]
    message: dict[str, Any]

    @classmethod
    def of(cls, message: dict[str, Any]) -> _Ask:
        """The message's fields, checked: a frame is a whole number, a point two numbers."""
        frame = message.get("frame", 1)
        if not isinstance(frame, int) or isinstance(frame, bool) or not 0 <= frame < 10**MAX_FRAME_DIGITS:
            raise ValueError(f"a frame is a frame's number, got {str(frame)[:20]!r}")
        raw = message.get("points", [])
        if not isinstance(raw, list) or not all(
            isinstance(p, list)
            and len(p) == 2
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)
            for p in raw
        ):
            raise ValueError("points are [x, y] pairs of numbers")
        points = tuple((float(p[0]), float(p[1])) for p in raw)
        return cls(str(message["op"]), frame, str(message.get("name", "")), points, message)


#: The page's boxes, by their op: what each turns on or off, in words for an error, and the
#: session's setter that turns it.
BOXES: dict[str, tuple[str, Callable[[Session, bool], None]]] = {
    "safe": ("safe mode", Session.set_safe_mode),
    "cast": ("cast shadows", Session.set_cast_shadows),
    "creases": ("creases", Session.set_creases),
    "parts": ("parts", Session.set_parts),
}


def _switch(ask: _Ask, what: str) -> bool:
    """A box's ``on``: true or false, nothing else (a string "false" is no way to say off)."""
    on = ask.message["on"]
    if not isinstance(on, bool):
        raise ValueError(f"{what}: on (true) or off (false), got {str(on)[:20]!r}")
    return on


def _view(view: FrameView) -> dict[str, Any]:
    return {
        "frame": view.number, "light": light_spec(view.light), "other_keys": [light_spec(k) for k in view.other_keys],
        "state": view.state, "approved": view.approved,
        "rejected": view.rejected, "ms": round(view.seconds * 1000, 2),
        "shades": [
            {
                "name": v.name, "kind": v.kind, "d": v.d, "points": [list(p) for p in v.points],
                "color": v.paint.color, "opacity": v.paint.opacity,
                "status": None if v.status is None else str(v.status),
                "method": None if v.method is None else str(v.method), "confidence": v.confidence,
                "seeded_here": v.seeded_here, "error": v.error,
                "tones": [_tone(name, d, v.paint) for name, d in v.tones],
                "pieces": [
                    {"tone": p.tone, "base": p.base, "colour": p.colour, "d": p.d, "glazed": p.glazed}
                    for p in v.pieces
                ],
            }
            for v in view.shades
        ],
    }  # fmt: skip
