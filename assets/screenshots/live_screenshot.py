"""Screenshot of the Rerun viewer while `uatv run --connect` streams the beach tow into it.

Starts a headless Rerun viewer (the SDK's version, 0.36.3), runs the default job streaming into
it, and asks the viewer for a screenshot once the run's checkpoint (`results.json`, written every
0.5 s of simulated time) has passed `--at` simulated seconds (the default, 93 s, is the hull on the
dune face). Needs `pip install rerun-sdk==0.36.3` (in a venv beside the 0.46.1 reference readers)
and a Vulkan driver (Debian `mesa-vulkan-drivers`: llvmpipe renders without a GPU).

    python assets/screenshots/live_screenshot.py --uatv target/debug/uatv \
        --rerun /path/to/venv/bin/rerun --out shot.png
"""

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

from rerun.experimental import ViewerClient


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_listening(port, timeout_s=60):
    start = time.time()
    while time.time() - start < timeout_s:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    sys.exit(f"the viewer did not listen on {port}")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--uatv", required=True)
    p.add_argument("--rerun", default="rerun")
    p.add_argument("--out", required=True)
    p.add_argument("--at", type=float, default=93.0, help="simulated time of the shot, s")
    p.add_argument("--size", default="1600x900")
    a = p.parse_args()
    port = free_port()
    viewer = subprocess.Popen(
        [a.rerun, "--headless", "--renderer", "vulkan", "--hide-welcome-screen",
         "--window-size", a.size, "--bind", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        # `rerun` may be a Python launcher: the viewer is its child, ended with its group.
        start_new_session=True)
    try:
        wait_listening(port)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        client = ViewerClient.connect(url)
        with tempfile.TemporaryDirectory() as out:
            run = subprocess.Popen([a.uatv, "run", "--out", out, "--connect", str(port)],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            results = os.path.join(out, "results.json")
            t = 0.0
            while run.poll() is None and t < a.at:
                try:
                    with open(results) as f:
                        t = json.load(f).get("time_s", 0.0)
                except (OSError, ValueError):
                    pass
                time.sleep(0.005)
            shot = os.path.abspath(a.out)
            if os.path.exists(shot):
                os.remove(shot)
            client.save_screenshot(shot)
            stdout, stderr = run.communicate()
            # The viewer writes the file on its next frame: wait for it before ending the viewer.
            start = time.time()
            while not (os.path.exists(shot) and os.path.getsize(shot) > 0):
                if time.time() - start > 60:
                    sys.exit("the viewer wrote no screenshot")
                time.sleep(0.2)
            time.sleep(1.0)
            print(f"screenshot requested at simulated t = {t:.1f} s", file=sys.stderr)
            print(stdout, stderr, file=sys.stderr)
    finally:
        os.killpg(viewer.pid, signal.SIGTERM)
        viewer.wait()


if __name__ == "__main__":
    main()
