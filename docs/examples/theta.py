"""Two of the paper's figures from Python: the single-post distribution of the scattering
angle theta with its theta_70, and theta_70 against the gap d of a row of five posts with the
fit theta_70 = (180/pi) D/d.

    python docs/examples/theta.py                  # prints the numbers, writes the figure
    python docs/examples/theta.py --trials 40 --sweep-trials 20 --no-figure     # quick

The numbers equal `scatter ensemble --trials 500 --seed 1` and `scatter sweep --trials 200
--seed 1` (docs/python.md). It needs pandas, and matplotlib for the figure.
"""

import argparse

import numpy as np

import snake_scatter as ss


def single_post(trials, seed):
    """The single-post ensemble: counted trials' theta in degrees, and theta_70 with its 95 %
    interval in degrees."""
    e = ss.ensemble(trials=trials, seed=seed)
    counted = e.trials[(e.trials["failure"] == "") & ~e.trials["unphysical"]]
    t70 = {k: np.degrees(v) for k, v in e.statistics["theta_70"].items()}
    return e, counted["theta_deg"].to_numpy(), t70


def row_sweep(trials, seed):
    """theta_70 against the gap, and the fit of D."""
    s = ss.sweep(gaps_cm=(4, 5, 5.7, 6.9, 9, 12, 16, 20), trials=trials, seed=seed)
    rows = s.points[s.points["gap_cm"].notna()]
    return s, rows, s.fits[0]["fit"]


def figure(theta, t70, rows, fit, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    a.hist(theta, bins=np.arange(-60, 61, 2.5), color="#0072B2", density=True)
    for sign in (-1, 1):
        a.axvline(sign * t70["value"], color="#D55E00", lw=1.5)
        a.axvspan(sign * t70["low"], sign * t70["high"], color="#D55E00", alpha=0.15, lw=0)
    a.set(xlabel="theta (degrees)", ylabel="probability density",
          title=f"one post: theta_70 = {t70['value']:.1f} deg [{t70['low']:.1f}, {t70['high']:.1f}]")
    d = rows["gap_cm"].to_numpy()
    y = rows["theta_70_deg"].to_numpy()
    err = [y - rows["theta_70_low_deg"].to_numpy(), rows["theta_70_high_deg"].to_numpy() - y]
    b.errorbar(d, y, yerr=err, fmt="o", color="#0072B2", capsize=3, label="simulation")
    grid = np.linspace(d.min() * 0.9, d.max() * 1.05, 200)
    b.plot(grid, np.degrees(fit["d"] / (grid / 100)), color="#D55E00",
           label=f"(180/pi) D/d, D = {fit['d'] * 100:.2f} cm")
    b.set(xlabel="gap d (cm)", ylabel="theta_70 (degrees)", title="a row of five posts")
    b.legend()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=500, help="single-post trials")
    parser.add_argument("--sweep-trials", type=int, default=200, help="trials per gap")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="docs/images/python_theta.png")
    parser.add_argument("--no-figure", action="store_true")
    args = parser.parse_args()
    e, theta, t70 = single_post(args.trials, args.seed)
    print(f"single post: {len(theta)} counted trials, fingerprint {e.fingerprint}")
    print(f"theta_70 = {t70['value']:.2f} deg [{t70['low']:.2f}, {t70['high']:.2f}]")
    s, rows, fit = row_sweep(args.sweep_trials, args.seed)
    for r in rows.itertuples():
        print(f"d = {r.gap_cm:5.1f} cm: theta_70 = {r.theta_70_deg:6.2f} deg "
              f"[{r.theta_70_low_deg:.2f}, {r.theta_70_high_deg:.2f}]")
    low, high = fit["d_interval"]
    print(f"D = {fit['d'] * 100:.3f} cm [{low * 100:.3f}, {high * 100:.3f}]")
    if not args.no_figure:
        figure(theta, t70, rows, fit, args.out)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
