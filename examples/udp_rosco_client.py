"""Example controller client for wtsim's UDP bridge: ROSCO on the other side of a socket.

Start the simulator first (it binds the socket and waits for this client):

    wtsim run --controller udp://127.0.0.1:50000 --wind 16 --tmax 150 --out runs/udp
    python examples/udp_rosco_client.py 127.0.0.1 50000

The client loads ROSCO's libdiscon.so with the NREL-5MW DISCON.IN through wtsim's
DISCON loader and answers every measurement datagram with ROSCO's commands.  A
vendor wraps their own controller the same way: anything that maps the
measurement vector to the command vector (docs/controller_io.md) will do.
"""
from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from wtsim.control.discon import DisconController
from wtsim.control.discon_library import prepare_rosco_param_file, redirect_fd_stdout, rosco_paths
from wtsim.control.udp import UdpControllerClient


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("host", nargs="?", default="127.0.0.1")
    ap.add_argument("port", nargs="?", type=int, default=50000)
    ap.add_argument("--dt", type=float, default=0.01, help="controller interval [s]")
    ap.add_argument("--connect-timeout", type=float, default=120.0,
                    help="how long to wait for the simulator's first sample [s] (it compiles its plant first)")
    args = ap.parse_args()
    lib, discon_in = rosco_paths()
    work = Path(tempfile.mkdtemp(prefix="rosco_client_"))
    param = prepare_rosco_param_file(discon_in, work)
    ctrl = DisconController(lib, param, dt_controller=args.dt, dt_sim=args.dt, out_root=str(work / "rosco"))
    client = UdpControllerClient(args.host, args.port)

    def answer(t, meas):
        return ctrl.step(t, meas) if ctrl.started else ctrl.start(t, meas)

    with redirect_fd_stdout(work / "rosco.log"):
        try:
            n = client.serve(answer, connect_timeout_s=args.connect_timeout)
        finally:
            ctrl.close()
            client.close()
    print(f"served {n} samples; ROSCO log in {work / 'rosco.log'}")


if __name__ == "__main__":
    main()
