"""Commissioning: every wizard in order, each proposal shown before/after and saved only on the operator's yes.

Order: encoder direction and counts per unit (before any loop is trusted),
drive tau/Kt, PID from the measured drive, gain matching, backlash per axis,
pitch map, homing margin. Each stage is a wizard built on the profile as the
previous stages left it; its proposal is a step the operator may decline
(`Wizard.decline`), which puts the engine's run-time values back.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Callable, Iterator

from console.calibration.wizard import Step, Wizard, WizardError
from console.profile import load_profile, save_profile_values

STAGES = ("encoder", "tau", "pid", "gains", "backlash", "pitch", "homing")
PROPOSING = ("tau", "pid", "gains", "backlash", "pitch")     # the others check and advise, nothing to save


class CommissionWizard(Wizard):
    """Stages of wizards; between stages, "Save <stage>?" with the before/after table."""

    name = "commission"

    def __init__(self, client, profile, *, stages: tuple[str, ...] = STAGES, repeats: int = 3,
                 pitch_axes: tuple[str, ...] = ("x", "y"), pitch_range: dict | None = None, **kw):
        unknown = set(stages) - set(STAGES)
        if unknown:
            raise ValueError(f"unknown stage(s) {', '.join(sorted(unknown))} (expected {', '.join(STAGES)})")
        self.stage_names = tuple(s for s in STAGES if s in stages)
        self.repeats = repeats
        self.pitch_axes = pitch_axes
        self.pitch_range = pitch_range or {}        # axis -> {"start":, "end":, "spacing":}
        self.current = profile                      # the profile as saved so far
        self.wizards: dict[str, Wizard] = {}
        self.changes: dict[str, list[tuple[str, Any, Any]]] = {}
        self.saved: dict[str, bool] = {}
        self.drive: dict[str, tuple[float, float]] = {}
        kw.pop("save", None)
        super().__init__(client, profile, save=False, **kw)

    # --- stages ---
    def _units(self) -> list[tuple[str, Callable[[], Wizard]]]:
        """(label, factory) per wizard run; backlash and pitch run once per axis."""
        from console.calibration.backlash import BacklashWizard
        from console.calibration.encoder_check import EncoderCheckWizard
        from console.calibration.gains import GainsWizard
        from console.calibration.homing_margin import HomingMarginWizard
        from console.calibration.pid import PidWizard
        from console.calibration.pitch import PitchWizard
        from console.calibration.tau import TauWizard
        c, opts = self.client, {"save": False, "profile_path": self.profile_path}
        table: dict[str, list[tuple[str, Callable[[], Wizard]]]] = {
            "encoder": [("encoder", lambda: EncoderCheckWizard(c, self.current, **opts))],
            "tau": [("tau", lambda: TauWizard(c, self.current, **opts))],
            "pid": [("pid", lambda: PidWizard(c, self.current, drive=dict(self.drive), **opts))],
            "gains": [("gains", lambda: GainsWizard(c, self.current, **opts))],
            "backlash": [(f"backlash {a}", lambda a=a: BacklashWizard(c, self.current, a, repeats=self.repeats, **opts))
                         for a in ("x", "y", "z")],
            "pitch": [(f"pitch {a}", lambda a=a: PitchWizard(c, self.current, a, **self.pitch_range.get(a, {}), **opts))
                      for a in self.pitch_axes],
            "homing": [("homing", lambda: HomingMarginWizard(c, self.current, **opts))],
        }
        return [unit for name in self.stage_names for unit in table[name]]

    def build_steps(self) -> list[Step]:
        steps = []
        for label, factory in self._units():
            preview = factory()                       # what it will move, on the profile as it is now
            moves = "; then ".join(s.moves for s in preview.steps if s.moves)
            steps.append(Step(f"Measure: {label}", moves, lambda label=label, f=factory: self._run(label, f)))
            if label.startswith(PROPOSING):
                steps.append(Step(f"Save {label}?", "", lambda label=label: self._save(label),
                                  skip=lambda label=label: self._decline(label)))
        return steps

    def _run(self, label: str, factory) -> Iterator[float]:
        wizard = factory()
        self.wizards[label] = wizard
        self.on_cancel(wizard._run_undo)
        for step in wizard.steps:
            self.note(f"{label}: {step.title}")
            gen = step.body()
            for wait in gen:
                self.progress = f"{label}: {wizard.progress or step.title}"
                yield wait
        self.log.extend(f"{label}: {line}" for line in wizard.log)
        if label == "tau":
            self.drive = {a: (f.km_rad_per_s_per_v, f.tau_s) for a, f in wizard.fits.items()}
        self.changes[label] = self._table(wizard.updates())

    def _table(self, updates: dict[str, Any]) -> list[tuple[str, Any, Any]]:
        data = tomllib.loads(Path(self.current.path).read_text(encoding="utf-8"))
        return [(key, _dotted(data, key), value) for key, value in updates.items()]

    def _save(self, label: str) -> Iterator[float]:
        wizard = self.wizards.get(label)
        if wizard is None:
            raise WizardError(f"measure {label} first")
        values = wizard.updates()
        if values:
            self.saved_path = save_profile_values(self.current.path, values)
            self.current = load_profile(self.saved_path)
            wizard._undo.clear()                      # saved: the run-time values now match the file
            wizard.after_save()
            self.note(f"saved {label}: {', '.join(values)} to {self.saved_path}")
        self.saved[label] = bool(values)
        return
        yield 0.0

    def _decline(self, label: str) -> None:
        wizard = self.wizards.get(label)
        if wizard is not None:
            wizard._run_undo()                        # the engine goes back to the profile's values
        self.saved[label] = False
        self.note(f"{label}: not saved (the engine is back on the profile's values)")

    # --- results ---
    def proposal(self) -> list[tuple[str, Any, Any]]:
        """The before/after rows of the stage whose save step is current."""
        step = self.step
        if step is None or not step.title.startswith("Save "):
            return []
        return self.changes.get(step.title[5:-1], [])

    def result(self) -> dict[str, Any]:
        out: dict[str, Any] = {"profile": str(self.saved_path or self.current.path), "stages": {}}
        for label, wizard in self.wizards.items():
            out["stages"][label] = {
                "result": wizard.result(),
                "changes": [{"key": k, "before": _short(b), "after": _short(a)} for k, b, a in self.changes.get(label, [])],
                "saved": self.saved.get(label, False),
            }
        from console.calibration.commission_truth import truth_table
        truth = truth_table(self)
        if truth:
            out["sim_check"] = truth
        return out


def _dotted(data: dict, key: str):
    node: Any = data
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _short(value):
    if isinstance(value, list):
        return f"{len(value)} rows"
    return value
