"""The pitch wizard measures through the engine: nominal targets, the map applied with set_axis, residual re-measured."""

import numpy as np

from calib_helpers import NEAR_HOME
from console.calibration.pitch import PitchWizard
from console.engine import connect
from console.gcode.canon import Kind
from console.profile import load_profile
from console.profile.schema import PitchPoint


def test_wizard_cuts_the_peak_tenfold_with_the_engine_applying_the_map(lc30a_copy):
    path = lc30a_copy({"sim.axes.x.pitch_error_amplitude": 0.003, "sim.axes.x.pitch_error_period": 2.0,
                       **NEAR_HOME})
    profile = load_profile(path)
    client = connect(profile, "sim", virtual=True)
    programs = []
    load = client.load_program

    def spy(blocks, name="program"):
        programs.append(blocks.copy())
        return load(blocks, name)

    client.load_program = spy
    wizard = PitchWizard(client, profile, "x", start=1.0, end=2.5, save=False)
    assert wizard.run_to_end() == "done", wizard.error
    out = wizard.result()
    assert out["peak_error_before"] > 0.002
    assert out["peak_error_after"] * 10 <= out["peak_error_before"]
    # the engine holds the new map (it did the correcting) ...
    held = client.engine.profile.axes["x"].pitch_map
    assert held == tuple(PitchPoint(*row) for row in out["pitch_map"])
    assert any(abs(p.fwd) > 1e-3 for p in held)
    # ... and neither traverse pre-compensated its own targets: every X target is nominal
    assert len(programs) == 2
    grid = set(np.round(np.r_[wizard.check, wizard.start - wizard.margin, wizard.end + wizard.margin], 6))
    for blocks in programs:
        lines = blocks[blocks["kind"] == int(Kind.LINE)]
        assert len(lines) > 2 * len(wizard.nodes)
        assert set(np.round(lines["end"][:, 0], 6)) <= grid
    client.close()


def test_pitch_traverse_raises_z_from_cut_depth_first(lc30a_copy):
    from console.calibration.machine import home, move_by
    profile = load_profile(lc30a_copy(NEAR_HOME))
    client = connect(profile, "sim", virtual=True)
    programs = []
    load = client.load_program
    client.load_program = lambda blocks, name="program": (programs.append(blocks.copy()), load(blocks, name))[1]

    def drive(gen):
        for wait in gen:
            client.sleep(wait)
    client.command("estop_reset")
    client.command("machine_on")
    client.sleep(0.1)
    drive(home(client, profile.homing_order))
    drive(move_by(client, "z", -1.0, profile.jog_feed))          # the tool at cut depth
    wizard = PitchWizard(client, profile, "x", start=1.0, end=1.3, save=False)
    assert "Z rises to Z-0.1 first" in wizard.step.moves          # said before anything moves
    assert wizard.run_to_end() == "done", wizard.error
    lines = programs[0][programs[0]["kind"] == int(Kind.LINE)]
    assert lines[0]["end"][2] == -0.1                             # the first move: Z up to the safe height ...
    assert lines[1]["end"][2] == -0.1 and lines[0]["end"][0] != lines[1]["end"][0]   # ... then X traverses
    assert client.status().machine_pos[2] > -0.11
    client.close()
