"""Saves killed at random moments and a save onto a full disk: the profile and its backup are never lost."""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from console.profile import PROFILE_DIR, load_profile

SAVER = """
import sys
from console.profile import save_profile_values
n = 0
while True:                      # save after save until killed
    n += 1
    save_profile_values(sys.argv[1], {"axes.x.backlash": 0.01 + (n % 50) / 1000})
"""


def _whole(path) -> bool:
    try:
        load_profile(path)
        return True
    except Exception:  # noqa: BLE001 - any failure to load is a lost file
        return False


def test_saves_killed_at_random_moments_lose_no_file(tmp_path, tally):
    profile = tmp_path / "mill.toml"
    shutil.copy(PROFILE_DIR / "lc30a.toml", profile)
    bak = tmp_path / "mill.toml.bak"
    rng = random.Random(20261216)
    lost = 0
    for _ in range(10):
        saver = subprocess.Popen([sys.executable, "-c", SAVER, str(profile)])
        time.sleep(rng.uniform(0.3, 1.2))                    # start-up is ~0.3 s: then saves in a loop
        saver.send_signal(signal.SIGKILL)
        saver.wait()
        tally["kills"] += 1
        tally["runs"] += 1
        lost += (not _whole(profile)) + (bak.exists() and not _whole(bak))
    tally["files_lost"] += lost
    assert lost == 0
    from console.profile import save_profile_values
    save_profile_values(profile, {"axes.x.backlash": 0.05})   # the next save sweeps the dead savers' temps
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mill.toml", "mill.toml.bak"]


FULL_DISK = textwrap.dedent("""
    import json, os, shutil, subprocess, sys
    mnt, template = sys.argv[1], sys.argv[2]
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=96k", "tmpfs", mnt], check=True)
    from console.profile import load_profile, save_profile_values

    def attempt(room):
        path = os.path.join(mnt, "mill.toml")
        for name in os.listdir(mnt):
            os.unlink(os.path.join(mnt, name))
        shutil.copy(template, path)
        save_profile_values(path, {"axes.x.backlash": 0.02})        # a .bak to lose
        with open(path, "a") as f:                                  # the machinist's notes: it grows
            f.write("# notes\\n" * 700)
        before, before_bak = open(path).read(), open(path + ".bak").read()
        filler = os.path.join(mnt, "filler")
        with open(filler, "wb", buffering=0) as f:                 # the disk fills up
            try:
                while True:
                    f.write(b"x" * 512)
            except OSError:
                pass
        while room and free() < room:                               # room for one new file, not two
            os.truncate(filler, max(0, os.path.getsize(filler) - 4096))
        try:
            save_profile_values(path, {"axes.x.backlash": 0.03})
            outcome = "saved"
        except Exception as exc:                                    # noqa: BLE001 - reported below
            outcome = f"{type(exc).__name__}: {exc}"
        after = open(path).read()
        return {"outcome": outcome, "profile": "old" if after == before else "new",
                "loads": load_profile(path).axes["x"].backlash,
                "bak": "old" if open(path + ".bak").read() == before_bak else (
                    "previous" if open(path + ".bak").read() == before else "broken"),
                "left": sorted(n for n in os.listdir(mnt) if n not in ("mill.toml", "mill.toml.bak", "filler"))}

    def free():
        st = os.statvfs(mnt)
        return st.f_bavail * st.f_frsize

    pages = -(-(os.path.getsize(template) + 5600) // 4096)       # the grown profile
    print(json.dumps({"full": attempt(0), "room_for_one": attempt(pages * 4096)}))
""")



def test_a_save_onto_a_full_disk_fails_cleanly(tmp_path, tally):
    """In a private mount namespace (unshare, as any user): a 96 kB tmpfs, filled before the save."""
    if shutil.which("unshare") is None:
        pytest.skip("no unshare: cannot make a small tmpfs here")
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    script = tmp_path / "full.py"
    script.write_text(FULL_DISK)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", sys.executable, str(script), str(mnt),
                           str(PROFILE_DIR / "lc30a.toml")], capture_output=True, text=True, timeout=60, env=env)
    if proc.returncode != 0 and ("mount" in proc.stderr or "unshare" in proc.stderr):
        pytest.skip(f"cannot make a tmpfs here: {proc.stderr.strip().splitlines()[-1]}")
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    full, room = result["full"], result["room_for_one"]
    tally["runs"] += 2
    tally["disk_full_saves"] += 2
    tally["files_lost"] += sum(r["bak"] == "broken" for r in (full, room))
    # no room at all: refused with the reason, the profile and the backup exactly as they were
    assert "No space left on device" in full["outcome"], full
    assert full["profile"] == "old" and full["bak"] == "old" and full["loads"] == pytest.approx(0.02)
    # room for the new file only: saved (the backup is a hard link, it needs no space) or refused cleanly;
    # never a short backup (the old code's copy2 left one truncated over the good one)
    if room["outcome"] == "saved":
        assert room["profile"] == "new" and room["bak"] == "previous" and room["loads"] == pytest.approx(0.03)
    else:
        assert room["profile"] == "old" and room["bak"] == "old", room
    assert full["left"] == [] and room["left"] == []            # no temp file on the full disk
