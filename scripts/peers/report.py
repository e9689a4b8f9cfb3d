"""Prints the peer benchmark's table: MuJoCo's free runs at each step against this engine's, in
the same run (`scripts/bench peers`). Reads the JSON lines of `free_cost` (OURS) and of
`mujoco_snake.py` (THEIRS) from the environment."""

import json
import os

ours = json.loads(os.environ["OURS"])
theirs = [json.loads(l) for l in os.environ["THEIRS"].splitlines() if l.startswith("{")]
finest = max(theirs, key=lambda r: r["steps_per_second"])
our_error = abs(ours["advance_per_cycle_cm"] / ours["converged_advance_per_cycle_cm"] - 1)
print(f"this engine: 1/{ours['steps_per_second']} s, {ours['s_per_40s'] * 1e3:.1f} ms per 40 s "
      f"(median of 9), advance {ours['advance_per_cycle_cm']:.2f} cm, "
      f"{our_error * 100:.2f} % from its converged {ours['converged_advance_per_cycle_cm']:.2f} cm")
print()
print("| MuJoCo step | advance per cycle (cm) | from its finest step | engine alone, s per 40 s (us a step) | / this engine | with the law in Python, s per 40 s |")
print("| --- | --- | --- | --- | --- | --- |")
for r in sorted(theirs, key=lambda r: r["steps_per_second"]):
    error = abs(r["advance_per_cycle_cm"] / finest["advance_per_cycle_cm"] - 1)
    print(f"| 1/{r['steps_per_second']:.0f} s | {r['advance_per_cycle_cm']:.2f} | {error * 100:.2f} % | "
          f"{r['engine_s_per_40s']:.3f} ({r['engine_us_per_step']:.1f}) | "
          f"{r['engine_s_per_40s'] / ours['s_per_40s']:.0f}x | {r['with_law_s_per_40s']:.2f} |")
# Equal accuracy: MuJoCo's coarsest step whose advance is as near its finest step's as this
# engine's is to its converged one, or within 0.1 %, whichever is looser; the finest where none.
tolerance = max(our_error, 0.001)
within = [r for r in theirs if r is not finest
          and abs(r["advance_per_cycle_cm"] / finest["advance_per_cycle_cm"] - 1) <= tolerance]
match = min(within, key=lambda r: r["steps_per_second"]) if within else finest
print()
print(f"at equal accuracy (MuJoCo's coarsest step within {tolerance * 100:.2g} % of its finest, 1/{match['steps_per_second']:.0f} s; "
      f"this engine is within {our_error * 100:.2f} % at 1/{ours['steps_per_second']} s), same run: "
      f"this engine is {match['engine_s_per_40s'] / ours['s_per_40s']:.0f}x faster than MuJoCo's engine alone, "
      f"{match['with_law_s_per_40s'] / ours['s_per_40s']:.0f}x than MuJoCo with the law")
print(f"a whole default trial here ({ours['s_per_trial'] * 1e3:.1f} ms, median of the first 40 of seed 1) against "
      f"MuJoCo's engine alone over 40 s at that step: {match['engine_s_per_40s'] / ours['s_per_trial']:.0f}x")
