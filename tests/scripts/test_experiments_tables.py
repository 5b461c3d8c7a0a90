#!/usr/bin/env python3
"""scripts/experiments --table-only on made-up runs: the complete / tour ratio per placement and
its mean, the unreachable share by reason, the reference-mesh line, and a run still going
("ended": "running", the periodic flush) left out. The expected figures are worked out by hand
from the summaries below."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def summary(t_r, reachable=90, ended=None, inside=0, ref_min=4.0):
    s = {
        "targets": 100, "reachable_targets": reachable, "completeness_percent": 88.0,
        "reachable_completeness_percent": 100.0, "complete": False,
        "mission_time_s": t_r + 5.0, "reachable_mission_time_s": t_r, "end_time_s": t_r + 35.0,
        "stalled": True, "diverged": False, "min_surface_distance_m": 3.5,
        "min_uav_separation_m": 4.0, "peak_v_mps": 15.0, "peak_u_mps2": 10.0, "dt_s": 0.05,
        "wall_time_s": 1.0, "law": "x", "violations": {"any": False},
        "limits": {"v_max_mps": 15.0, "a_max_mps2": 10.0, "clearance_margin_m": 3.0,
                   "separation_m": 3.0},
        "unreachable_by_reason": {"projection_outside_q": 7, "patchy": 3, "no_clearance": 0,
                                  "enclosed": 0},
        "reference": {"samples_inside": inside, "min_surface_distance_m": ref_min},
    }
    if ended:
        s["ended"] = ended
    return s


def main():
    runs = {
        ("complete", "n05-paper"): summary(100.0),
        ("centralised-tour", "n05-paper"): summary(125.0, ref_min=3.25),
        ("complete", "n05-seed1"): summary(90.0),
        ("centralised-tour", "n05-seed1"): summary(100.0),
        # Still going: must not count (it would make the N = 10 mean 0.10).
        ("complete", "n10-seed1"): summary(10.0, ended="running", inside=7),
        ("centralised-tour", "n10-seed1"): summary(100.0),
    }
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        for (law, start), s in runs.items():
            d = out / "b9scan" / law / start
            d.mkdir(parents=True)
            (d / "summary.json").write_text(json.dumps(s))
        subprocess.check_call([sys.executable, str(ROOT / "scripts" / "experiments"), "--table-only",
                               "--out", str(out), "--structures", "b9scan", "--n", "5,10",
                               "--seeds", "1", "--laws", "complete,centralised-tour"],
                              stdout=subprocess.DEVNULL)
        text = (out / "tables.md").read_text()
    expected = [
        "| 5 | paper: 100.0 / 125.0 s = **0.80**<br>seed1: 90.0 / 100.0 s = **0.90** "
        "| 0.85 (2 placements) |",
        "Unreachable: 10 of 100 targets (10.0 %): `projection_outside_q` 7, `patchy` 3.",
        "Against the reference mesh, over all 5 runs: 0 UAV samples inside it, minimum distance "
        "3.25 m.",
    ]
    bad = [e for e in expected if e not in text]
    if "| 10 |" in text.split("complete law against the tour")[1].split("Unreachable")[0]:
        bad.append("a ratio row for N = 10, whose complete run had not ended")
    if bad:
        print("tables.md:\n" + text, file=sys.stderr)
        for e in bad:
            print("missing or wrong: " + e, file=sys.stderr)
        return 1
    print("experiments tables: ratios, mean, unreachable reasons and reference line as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
