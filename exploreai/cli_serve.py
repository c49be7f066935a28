"""``exploreai serve APP``: serve an app over the bridge, so that ``exploreai explore
bridge:tcp://HOST:PORT`` (in another process, or on another machine) can explore it."""

from __future__ import annotations

import typer

__all__ = ["register", "serve"]


def serve(app_id: str = typer.Argument(..., metavar="APP", help="the app to serve: a built-in scene (bar), "
                                                                "an app id (world:cabin@blocked-door) or a spec path"),
          host: str = typer.Option("127.0.0.1", help="the address to listen on (0.0.0.0: every interface; the "
                                                     "protocol has no authentication)"),
          port: int = typer.Option(0, help="the port (0: any free one; the line printed at start says which)"),
          width: int = typer.Option(640, help="frame width in pixels (16..1280)"),
          height: int = typer.Option(360, help="frame height in pixels (16..720)"),
          depth: bool = typer.Option(True, "--depth/--rgb-only", help="send the depth image when the app has one"),
          once: bool = typer.Option(False, "--once", help="exit after the first client's session")) -> None:
    """Serve an app over the bridge protocol (docs/bridge.md), one client at a time, until Ctrl-C."""
    from .app import make
    from .bridge import PROTOCOL, VERSION, BridgeServer
    from .runner import _app_id

    if not 0 <= port <= 65535:
        raise typer.BadParameter(f"must be within 0..65535 (got {port})", param_hint="--port")
    the_id = _app_id(app_id)
    extra = {"depth": depth} if the_id.startswith(("world:", "thor:", "doom:")) else {}
    app = make(the_id, width=width, height=height, **extra)
    server = BridgeServer(app, host, port).open()
    typer.echo(f"serving {the_id} on {server.address} ({PROTOCOL}/{VERSION}); explore it with: "
               f"exploreai explore bridge:{server.address} --out DIR", err=False)
    try:
        server.serve(sessions=1 if once else None,
                     on_session=lambda peer: typer.echo(f"session from {peer}", err=True))
    except KeyboardInterrupt:
        pass
    finally:
        server.close()
        app.close()


def register(app: typer.Typer) -> None:
    app.command("serve")(serve)
