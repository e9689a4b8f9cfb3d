"""A small SVG plot for the study scripts: lines with 95 % interval bars against a logarithmic
x axis, written without any package beyond Python's own."""

import math

COLOURS = ["#0072b2", "#e69f00", "#009e73", "#d55e00", "#cc79a7"]


def log_plot(path, series, xlabel, ylabel, width=640, height=420):
    """Writes `series` ({label: [(x, y, low, high), ...]}) to `path` as an SVG: x on a log
    scale, y from 0, each point with its interval, and a key above the plot."""
    left, right, top, bottom = 64, 20, 56, 52
    points = [p for s in series.values() for p in s]
    x0 = math.floor(math.log10(min(p[0] for p in points)))
    x1 = math.ceil(math.log10(max(p[0] for p in points)))
    y1 = max(p[3] for p in points) * 1.1
    step = nice_step(y1 / 5)
    y1 = math.ceil(y1 / step) * step

    def sx(x):
        return left + (math.log10(x) - x0) / (x1 - x0) * (width - left - right)

    def sy(y):
        return height - bottom - y / y1 * (height - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="13">',
           f'<rect width="{width}" height="{height}" fill="white"/>']
    for e in range(x0, x1 + 1):
        x = sx(10 ** e)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{height - bottom}" stroke="#ddd"/>')
        out.append(f'<text x="{x:.1f}" y="{height - bottom + 18}" text-anchor="middle">{10 ** e:g}</text>')
    y = 0.0
    while y <= y1 + 1e-9:
        out.append(f'<line x1="{left}" y1="{sy(y):.1f}" x2="{width - right}" y2="{sy(y):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{sy(y) + 4:.1f}" text-anchor="end">{y:g}</text>')
        y += step
    out.append(f'<text x="{(left + width - right) / 2}" y="{height - 12}" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text transform="translate(16 {(top + height - bottom) / 2}) rotate(-90)" '
               f'text-anchor="middle">{ylabel}</text>')
    key_x = left
    for (label, pts), colour in zip(series.items(), COLOURS):
        pts = sorted(pts)
        line = " ".join(f"{sx(x):.1f},{sy(v):.1f}" for x, v, _, _ in pts)
        out.append(f'<polyline points="{line}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for x, v, lo, hi in pts:
            out.append(f'<line x1="{sx(x):.1f}" y1="{sy(lo):.1f}" x2="{sx(x):.1f}" y2="{sy(hi):.1f}" '
                       f'stroke="{colour}" stroke-width="1.5"/>')
            out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(v):.1f}" r="3" fill="{colour}"/>')
        out.append(f'<rect x="{key_x}" y="{top - 30}" width="14" height="4" fill="{colour}"/>')
        out.append(f'<text x="{key_x + 18}" y="{top - 24}">{label}</text>')
        key_x += 24 + 8 * len(label)
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def nice_step(raw):
    """1, 2 or 5 times a power of ten, at least `raw`."""
    power = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 5, 10):
        if m * power >= raw:
            return m * power
    return 10 * power
