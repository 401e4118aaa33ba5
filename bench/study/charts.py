#!/usr/bin/env python3
"""Charts and a summary of the speed-versus-accuracy study (docs/study.md) from its CSV.

    charts.py STUDY_CSV OUT_DIR            writes the charts (PNG and SVG) and summary.txt to OUT_DIR
    charts.py --summary-only STUDY_CSV     prints the summary; needs no matplotlib (the smoke test)
"""
import csv
import math
import os
import statistics
import sys
from collections import defaultdict

RMSE_GOAL = 0.01  # "within 1% RMSE of the reference": linear values in [0, 1]
ZERO_FLOOR = 1e-9  # where a difference of exactly 0 is drawn on a log axis
SHADERS = ["brick", "brick_aa", "wood", "wood_trig", "wood_z", "wood_noise", "fractalsum", "marble"]
OBJECTS = ["plane", "sphere"]
# The shader as shipped, point-sampled: the supersampling series each other technique is weighed against.
SHIPPED = ("supersampling", "float", "clamped")
BANDLIMIT = "bandlimit"  # the shader compiled with --bandlimit: VM times only (it has no native twin)


def number(s):
    return float(s) if s not in ("", None) else None


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("spp", "width", "threads", "runs", "reference_spp"):
            r[k] = int(r[k]) if r[k] else None
        for k in ("vm_seconds", "native_seconds", "vm_native_ratio", "vm_cpu_seconds", "native_cpu_seconds", "cpu_ratio",
                  "vm_surface_seconds", "native_surface_seconds", "surface_ratio", "rmse", "max_error",
                  "vm_native_max_diff", "reference_change", "float_double_max_diff", "load_average"):
            r[k] = number(r.get(k))
    return rows


def series_key(r):
    """What a line in an error-against-time chart joins: one technique and noise, over spp."""
    return (r["shader"], r["technique"], r["noise"])


def series_label(key):
    shader, technique, noise = key
    parts = [shader] if shader in ("brick", "brick_aa") else []
    parts.append("--bandlimit (VM only)" if technique == BANDLIMIT else technique)
    if noise != "-":
        parts.append(noise + " noise")
    return ", ".join(parts)


def configs(rows, object_=None, vm_only=True):
    out = [r for r in rows if r["study"] == "config" and (object_ is None or r["object"] == object_)]
    return [r for r in out if r["vm_seconds"] is not None] if vm_only else out


def pareto(points):
    """The points no other point beats in both time and error: (time, error, row), fastest first."""
    front, best = [], math.inf
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def chart_groups(rows):
    """One chart per shader; brick_aa is brick's antialiased series, so the two share a chart."""
    present = {r["shader"] for r in configs(rows)}
    groups = []
    for s in SHADERS:
        if s == "brick_aa" and "brick" in present:
            continue
        members = ["brick", "brick_aa"] if s == "brick" else [s]
        members = [m for m in members if m in present]
        if members:
            groups.append((s if s != "brick" or len(members) == 1 else "brick", members))
    return groups


def interpolate_time(curve, error):
    """The time at which a curve (time, error) points, sorted by time, reaches `error`, by
    log-log interpolation; beyond its last point, by the slope of its last two (flagged)."""
    pts = sorted(curve)
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if (e0 - error) * (e1 - error) <= 0 and e0 != e1:
            f = (math.log(error) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0))), False
    if len(pts) >= 2 and error < pts[-1][1]:
        (t0, e0), (t1, e1) = pts[-2], pts[-1]
        if e1 < e0:
            slope = (math.log(t1) - math.log(t0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t1) + slope * (math.log(error) - math.log(e1))), True
    return None, False


def shipped_curve(rows, shader, obj):
    """(VM time, RMSE) of the shader as shipped, point-sampled, over its sample counts."""
    return [(r["vm_seconds"], r["rmse"]) for r in configs(rows, obj) if r["shader"] == shader
            and r["technique"] in SHIPPED and r["noise"] in ("-", "gradient") and r["rmse"]]


def summary(rows):
    lines = []
    add = lines.append
    refs = [r for r in rows if r["study"] == "reference"]
    if refs:
        add("References (spp; RMSE moved by the last doubling; largest change of a configuration's RMSE):")
        for r in refs:
            noise = "" if r["noise"] == "-" else f", {r['noise']} noise"
            add(f"  {r['shader']} on the {r['object']}{noise}: {r['spp']} spp; image {r['rmse']:.2e}; "
                f"configurations {r['reference_change']:.2e}; {r['native_seconds']:.1f} s of extra renders")
    add("")
    add("VM/native time ratio, medians over the default configuration's sample counts: whole render (wall time, "
        "CPU time), surface shading only (CPU time)")
    for shader in SHADERS:
        for obj in OBJECTS:
            r = default_ratios(rows, shader, obj)
            if r:
                add(f"  {shader:<10} {obj:<6} " + "  ".join(f"{v:5.2f}" for v in r))
    add("")
    add(f"Cheapest VM configuration with RMSE <= {RMSE_GOAL} (the shader's own noise; other variants in brackets):")
    for shader in SHADERS:
        for obj in OBJECTS:
            cands = [r for r in configs(rows, obj) if r["shader"] == shader]
            own = [r for r in cands if r["noise"] in ("-", "gradient") and r["rmse"] is not None and r["rmse"] <= RMSE_GOAL]
            other = [r for r in cands if r["noise"] not in ("-", "gradient") and r["rmse"] is not None
                     and r["rmse"] <= RMSE_GOAL]
            if not cands:
                continue
            text = describe_best(own)
            if other:
                text += f" [{describe_best(other)}]"
            add(f"  {shader:<10} {obj:<6} {text}")
    add("")
    add("Analytic antialiasing (brick_aa) against supersampling (brick) at equal error:")
    for obj in OBJECTS:
        brick = shipped_curve(rows, "brick", obj)
        aa = sorted((r for r in configs(rows, obj) if r["shader"] == "brick_aa" and r["rmse"]), key=lambda r: r["spp"])
        for r in aa:
            t, extrapolated = interpolate_time(brick, r["rmse"])
            if t is None:
                add(f"  {obj}: brick_aa at {r['spp']} spp (RMSE {r['rmse']:.2e}, {r['vm_seconds']:.3f} s): "
                    "brick never gets that close")
                continue
            add(f"  {obj}: brick_aa at {r['spp']} spp: RMSE {r['rmse']:.2e} in {r['vm_seconds']:.3f} s; brick needs "
                f"{t:.3f} s{' (extrapolated)' if extrapolated else ''}: {t / r['vm_seconds']:.1f}x")
    bl = [r for r in configs(rows) if r["technique"] == BANDLIMIT and r["rmse"]]
    if bl:
        add("")
        add("--bandlimit against supersampling the shader as shipped at equal error (VM wall time):")
    for shader in SHADERS:
        for obj in OBJECTS:
            curve = shipped_curve(rows, shader, obj)
            for r in sorted((r for r in bl if r["shader"] == shader and r["object"] == obj), key=lambda r: r["spp"]):
                head = (f"  {shader:<10} {obj:<6} bandlimit at {r['spp']} spp: RMSE {r['rmse']:.2e} in "
                        f"{r['vm_seconds']:.3f} s; ")
                if curve and r["rmse"] >= max(e for _, e in curve):
                    t0, e0 = min(curve)
                    add(head + f"supersampling at its fewest spp is as good ({e0:.2e} in {t0:.3f} s): "
                        f"{t0 / r['vm_seconds']:.2f}x")
                    continue
                t, extrapolated = interpolate_time(curve, r["rmse"])
                if t is None:
                    add(head + "supersampling never gets that close")
                    continue
                add(head + f"supersampling needs {t:.3f} s{' (extrapolated)' if extrapolated else ''}: "
                    f"{t / r['vm_seconds']:.1f}x")
    for study in ("resolution", "threads"):
        part = [r for r in rows if r["study"] == study]
        if not part:
            continue
        add("")
        add(f"{study}: VM and native wall time (s)")
        for r in part:
            add(f"  {r['shader']:<10} {r['width']}x{r['width']} {r['threads']} thread(s): VM {r['vm_seconds']:.3f}  "
                f"native {r['native_seconds']:.3f}")
    return "\n".join(lines) + "\n"


def default_ratios(rows, shader, obj):
    """VM/native (wall, CPU, shading CPU) for the shader as shipped, medians over its spp sweep."""
    base = [r for r in configs(rows, obj) if r["shader"] == shader and r["noise"] in ("-", "gradient")
            and r["technique"] in ("supersampling", "analytic AA", "float", "clamped")]
    if not base:
        return None
    out = []
    for k in ("vm_native_ratio", "cpu_ratio", "surface_ratio"):
        vals = [r[k] for r in base if r[k] is not None]
        out.append(statistics.median(vals) if vals else float("nan"))
    return out


def describe_best(cands):
    if not cands:
        return "none"
    r = min(cands, key=lambda r: r["vm_seconds"])
    noise = "" if r["noise"] == "-" else f", {r['noise']} noise"
    return (f"{r['shader']} {r['technique']}{noise}, {r['spp']} spp: {r['vm_seconds']:.3f} s, "
            f"RMSE {r['rmse']:.2e}")


# --- charts ------------------------------------------------------------------------------------------

def draw(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def save(fig, name):
        fig.savefig(os.path.join(out, name + ".png"), dpi=110)
        fig.savefig(os.path.join(out, name + ".svg"))
        plt.close(fig)

    styles = {}
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    def style(key):
        if key not in styles:
            styles[key] = palette[len(styles) % len(palette)]
        return styles[key]

    # Error against time, one chart per shader, the Pareto front marked.
    for name, members in chart_groups(rows):
        fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
        for ax, obj in zip(axes, OBJECTS):
            pts = [r for r in configs(rows, obj) if r["shader"] in members and r["rmse"]]
            by = defaultdict(list)
            for r in pts:
                by[series_key(r)].append(r)
            for key, rs in by.items():
                rs.sort(key=lambda r: r["spp"])
                smooth = key[1] == BANDLIMIT
                ax.plot([r["vm_seconds"] for r in rs], [r["rmse"] for r in rs], "D--" if smooth else "o-",
                        color=style(key), ms=6 if smooth else 4, lw=1.6 if smooth else 1.2, label=series_label(key))
                for r in rs:
                    ax.annotate(str(r["spp"]), (r["vm_seconds"], r["rmse"]), textcoords="offset points",
                                xytext=(3, 3), fontsize=6.5, color=style(key))
            front = pareto([(r["vm_seconds"], r["rmse"], r) for r in pts])
            if front:
                xs = [p[0] for p in front]
                ys = [p[1] for p in front]
                ax.step(xs, ys, where="post", color="black", lw=0.8, alpha=0.6)
                ax.plot(xs, ys, "o", mfc="none", mec="black", ms=9, mew=1.0, label="Pareto front")
            ax.axhline(RMSE_GOAL, color="grey", ls=":", lw=0.8)
            ax.set_xscale("log")
            ax.set_yscale("log")
            runs = sorted({r["runs"] for r in pts})
            ax.set_xlabel(f"VM wall time per {pts[0]['width'] if pts else 256}² image (s, median of "
                          f"{'/'.join(map(str, runs)) or '?'} runs)")
            ax.set_ylabel("RMSE against the converged reference")
            ax.set_title(f"{' / '.join(members)} on the {obj}")
            ax.grid(True, which="both", alpha=0.25)
            if pts:
                ax.legend(fontsize=7, loc="best", framealpha=0.85)
        fig.suptitle("Error against time through the VM (numbers: samples per pixel; diamonds: --bandlimit; "
                     "dotted: RMSE 0.01; the front is over every configuration in the panel)", fontsize=10)
        fig.tight_layout()
        save(fig, f"pareto_{name}")

    # Error against samples per pixel for brick and brick_aa: analytic filtering and supersampling
    # compose (each sample filters its own share of the pixel), so both fall without a floor.
    conv = [r for r in configs(rows) if r["shader"] in ("brick", "brick_aa") and r["technique"] != BANDLIMIT
            and r["rmse"]]
    if conv:
        fig, ax = plt.subplots(figsize=(7, 5))
        by = defaultdict(list)
        for r in conv:
            by[(r["shader"], r["object"])].append(r)
        for (shader, obj), rs in sorted(by.items()):
            rs.sort(key=lambda r: r["spp"])
            ax.plot([r["spp"] for r in rs], [r["rmse"] for r in rs], "o-" if obj == "plane" else "s--",
                    color=style(("conv", shader)), ms=4, lw=1.2, label=f"{shader}, {obj}")
        refs = [r for r in rows if r["study"] == "reference" and r["shader"] == "brick" and r["rmse"]]
        for r in refs:
            ax.axhline(r["rmse"], color="grey", ls=":" if r["object"] == "plane" else "-.", lw=0.8,
                       label=f"the {r['object']} reference's last doubling ({r['rmse']:.1e})")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xlabel("samples per pixel")
        ax.set_ylabel("RMSE against the converged reference")
        ax.set_title("brick point-sampled and brick_aa filtered over each sample's cell", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best", framealpha=0.85)
        fig.tight_layout()
        save(fig, "convergence_brick")

    # VM/native ratios.
    labels = [sh for sh in SHADERS if any(default_ratios(rows, sh, o) for o in OBJECTS)]
    if labels:
        fig, axes = plt.subplots(1, 3, figsize=(16, 4.6), sharey=True)
        width = 0.38
        panels = (("whole render, wall time", 0), ("whole render, CPU time", 1),
                  ("surface shader only, CPU time (lights excluded)", 2))
        top = 1.2
        for ax, (title, k) in zip(axes, panels):
            for n, obj in enumerate(OBJECTS):
                vals = [(default_ratios(rows, sh, obj) or [0, 0, 0])[k] for sh in labels]
                xs = [i + (n - 0.5) * width for i in range(len(labels))]
                ax.bar(xs, vals, width, label=obj)
                for x, v in zip(xs, vals):
                    ax.text(x, v + 0.02, f"{v:.2f}", ha="center", fontsize=6.5)
                top = max(top, max(vals) * 1.15)
            ax.axhline(1.0, color="black", lw=0.8)
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels(labels, rotation=30, ha="right")
            ax.set_title(title, fontsize=10)
            ax.legend(fontsize=8)
        axes[0].set_ylabel("VM time / native time")
        axes[0].set_ylim(0, top)
        fig.suptitle("The VM against native C++ in the same renderer (medians over 1-256 spp, shipped parameters; "
                     "below 1 the VM is faster)", fontsize=10)
        fig.tight_layout()
        save(fig, "vm_native_ratio")

    # Time against resolution.
    res = [r for r in rows if r["study"] == "resolution"]
    if res:
        fig, ax = plt.subplots(figsize=(7, 5))
        for shader in sorted({r["shader"] for r in res}):
            rs = sorted((r for r in res if r["shader"] == shader), key=lambda r: r["width"])
            px = [r["width"] ** 2 for r in rs]
            ax.plot(px, [r["vm_seconds"] for r in rs], "o-", label=f"{shader}, VM", color=style(("res", shader)))
            ax.plot(px, [r["native_seconds"] for r in rs], "s--", label=f"{shader}, native", mfc="none",
                    color=style(("res", shader)))
        first = min(res, key=lambda r: r["width"])
        x0 = first["width"] ** 2
        ax.plot([x0, 4096 ** 2], [first["vm_seconds"], first["vm_seconds"] * 4096 ** 2 / x0], ":", color="grey",
                label="proportional to pixels")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks([r["width"] ** 2 for r in sorted(res, key=lambda r: r["width"]) if r["shader"] == first["shader"]])
        ax.set_xticklabels([f"{r['width']}²" for r in sorted(res, key=lambda r: r["width"])
                            if r["shader"] == first["shader"]])
        ax.set_xlabel("pixels")
        ax.set_ylabel("wall time (s, median)")
        ax.set_title(f"Time against resolution (sphere, 1 spp, {first['threads']} threads)")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8)
        fig.tight_layout()
        save(fig, "resolution")

    # Time against threads.
    thr = [r for r in rows if r["study"] == "threads"]
    if thr:
        shaders = [sh for sh in SHADERS if any(r["shader"] == sh for r in thr)]
        fig, axes = plt.subplots(1, 2, figsize=(14, 4.6))
        width = 0.2
        for ax, kind, title in ((axes[0], "seconds", "wall time"), (axes[1], "cpu_seconds", "CPU time (both threads)")):
            for k, (which, threads) in enumerate((("vm", 1), ("vm", 2), ("native", 1), ("native", 2))):
                vals = []
                for sh in shaders:
                    r = [r for r in thr if r["shader"] == sh and r["threads"] == threads]
                    vals.append((r[0][f"{which}_{kind}"] or 0) if r else 0)
                xs = [i + (k - 1.5) * width for i in range(len(shaders))]
                ax.bar(xs, vals, width, hatch="" if which == "vm" else "//", color=palette[threads - 1],
                       alpha=0.9 if which == "vm" else 0.5,
                       label=f"{'VM' if which == 'vm' else 'native'}, {threads} thread{'s' if threads > 1 else ''}")
            ax.set_xticks(range(len(shaders)))
            ax.set_xticklabels(shaders, rotation=30, ha="right")
            ax.set_ylabel("seconds (median)")
            ax.set_title(title)
            ax.legend(fontsize=8)
        loads = [r["load_average"] for r in thr if r["load_average"] is not None]
        size = thr[0]["width"]
        load_text = f"; machine load average {statistics.median(loads):.1f} on 2 cores" if loads else ""
        fig.suptitle(f"Time against threads (sphere, {size}x{size}, 1 spp{load_text})", fontsize=10)
        fig.tight_layout()
        save(fig, "threads")

    # Float against double (native).
    dbl = [r for r in configs(rows, vm_only=False) if r["precision"] == "double"]
    if dbl:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
        for shader in [s for s in SHADERS if any(r["shader"] == s for r in dbl)]:
            d = sorted((r for r in dbl if r["shader"] == shader), key=lambda r: r["spp"])
            obj = d[0]["object"]
            f = {r["spp"]: r for r in configs(rows, obj) if r["shader"] == shader and r["noise"] == "gradient"
                 and r["technique"] in ("float", "clamped")}
            pairs = [(r, f[r["spp"]]) for r in d if r["spp"] in f]
            c = style(("prec", shader))
            axes[0].plot([p[0]["spp"] for p in pairs], [p[0]["native_seconds"] / p[1]["native_seconds"] for p in pairs],
                         "o-", color=c, label=f"{shader} ({obj})")
            diffs = [(r["spp"], r["float_double_max_diff"]) for r in d if r["float_double_max_diff"] is not None]
            # Identical images (a difference of 0) sit on the floor line, hollow.
            axes[1].plot([x for x, _ in diffs], [max(y, ZERO_FLOOR) for _, y in diffs], "-", color=c)
            axes[1].plot([x for x, y in diffs if y > 0], [y for _, y in diffs if y > 0], "o", color=c,
                         label=f"{shader} ({obj})")
            axes[1].plot([x for x, y in diffs if y == 0], [ZERO_FLOOR for _, y in diffs if y == 0], "o", mfc="none",
                         color=c)
        axes[0].axhline(1.0, color="black", lw=0.8)
        axes[0].set_xscale("log", base=2)
        axes[0].set_xlabel("samples per pixel")
        axes[0].set_ylabel("native wall time, double / float")
        axes[0].set_title("Cost of the noise pattern in double (native)")
        axes[0].legend(fontsize=8)
        if any(r["float_double_max_diff"] is not None for r in dbl):
            axes[1].set_xscale("log", base=2)
            axes[1].set_yscale("log")
            axes[1].axhline(ZERO_FLOOR, color="grey", ls=":", lw=0.8)
            axes[1].annotate("hollow, on this line: identical images", (1, ZERO_FLOOR), textcoords="offset points",
                             xytext=(0, 5), fontsize=7, color="grey")
        axes[1].set_xlabel("samples per pixel")
        axes[1].set_ylabel("largest |double - float| over the image")
        axes[1].set_title("How far the double image is from the float one")
        axes[1].legend(fontsize=8)
        fig.tight_layout()
        save(fig, "precision")

    # The references.
    refdir = os.path.join(out, "references")
    names = [(s, o) for s in SHADERS if s != "brick_aa" for o in OBJECTS]
    files = []
    for s, o in names:
        for candidate in (f"{s}_{o}.png", f"{s}_{o}_gradient.png"):
            if os.path.exists(os.path.join(refdir, candidate)):
                files.append((s, o, os.path.join(refdir, candidate)))
                break
    if files:
        import matplotlib.image as mpimg
        spp = {(r["shader"], r["object"]): r["spp"] for r in rows if r["study"] == "reference"
               and r["noise"] in ("-", "gradient")}
        cols = 7
        fig, axes = plt.subplots(2, cols, figsize=(2.2 * cols, 5.6))
        for ax in axes.flat:
            ax.axis("off")
        shaders = [s for s in SHADERS if s != "brick_aa"]
        for s, o, path in files:
            ax = axes[OBJECTS.index(o)][shaders.index(s)]
            ax.imshow(mpimg.imread(path))
            ax.set_title(f"{s}, {o}\n{spp.get((s, o), '?')} spp", fontsize=8)
        fig.suptitle("The converged references (256x256, gradient noise, octaves unclamped)", fontsize=10)
        fig.tight_layout()
        save(fig, "references")


def main(argv):
    if len(argv) == 3 and argv[1] == "--summary-only":
        sys.stdout.write(summary(load(argv[2])))
        return 0
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    rows = load(argv[1])
    text = summary(rows)
    with open(os.path.join(argv[2], "summary.txt"), "w") as f:
        f.write(text)
    sys.stdout.write(text)
    draw(rows, argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
