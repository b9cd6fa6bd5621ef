"""The report: markdown + PNG figures (the memo's Figs. 3, 5, 6, Tables 1, 2) and the memo side by side."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

MEMO = {  # Pekelis & Hery 2014, Table 1, sec. 6, sec. 7
    "aa": {"b": 1.03, "a": 0.086, "ratio": 1.0, "n_hat": None},
    "as": {"b": 1.72, "a": 0.216, "ratio": 1.0, "n_hat": 8},
    "sr": {"b": 1.515, "a": 0.31, "ratio": 1.069, "n_hat": 30},
}


def _f(x, d=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "∞" if isinstance(x, float) and math.isinf(x) else "—"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{x:.{d}g}"


def _table(df, cols, headers=None):
    headers = headers or cols
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(_f(r[c]) if not isinstance(r[c], str) else r[c] for c in cols) + " |")
    return "\n".join(lines)


def figures(res, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    conv, avg, methods = res["conv"], res["avg"], res["methods"]
    colors = {m: plt.cm.tab10(i % 10) for i, m in enumerate(methods)}
    paths = {}

    # Fig. 3 left / Fig. 6: fitted convergence with the data points and the rate-1 fit
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for m in methods:
        g = avg[avg["method"] == m]
        ax.loglog(g["n"], g["D"], "o", color=colors[m], ms=4)
        nn = np.geomspace(g["n"].min(), g["n"].max(), 100)
        c = conv.loc[m]
        ax.loglog(nn, c["a"] * nn ** -c["b"], "-", color=colors[m], label=f"{m}: b = {c['b']:.3f}")
        a1 = math.exp(np.mean(np.log(g["D"]) + np.log(g["n"])))
        ax.loglog(nn, a1 / nn, ":", color=colors[m], lw=0.8)
    ax.set_xlabel("light samples n")
    ax.set_ylabel("D (scene average)")
    ax.set_title("Convergence: fits (solid), rate-1 fits (dotted)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    paths["convergence"] = os.path.join(out_dir, "convergence.png")
    fig.savefig(paths["convergence"], dpi=110)
    plt.close(fig)

    # Fig. 3 right: ratio curves with the thresholds and the n-hat lines
    if res["pref_curves"]:
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        pref = res["pref"].set_index("method")
        for m, (curve, c_thr) in res["pref_curves"].items():
            ax.semilogx(curve["n"], curve["r"], "-", color=colors[m], label=f"{m} / {res['baseline']}")
            lo, hi = np.exp(curve["log_r"] - 1.96 * curve["se"]), np.exp(curve["log_r"] + 1.96 * curve["se"])
            ax.fill_between(curve["n"], lo, hi, color=colors[m], alpha=0.15)
            ax.axhline(c_thr, color=colors[m], lw=0.7, ls=":")
            nh = pref.loc[m, "n_hat"]
            if math.isfinite(nh):
                ax.axvline(nh, color=colors[m], ls="--", lw=1)
                ax.text(nh, c_thr, f" n̂={int(nh)}", color=colors[m], fontsize=8)
            raw = avg[avg["method"] == m].set_index("n")["D"] / avg[avg["method"] == res["baseline"]].set_index("n")["D"]
            ax.semilogx(raw.index, raw.values, "o", color=colors[m], ms=3)
        ax.set_xlabel("light samples n")
        ax.set_ylabel(f"r_n = D_m,n / D_{res['baseline']},n")
        ax.set_title("Ratios (fit, 95% band, data); dotted: threshold c; dashed: n̂")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        paths["ratios"] = os.path.join(out_dir, "ratios.png")
        fig.savefig(paths["ratios"], dpi=110)
        plt.close(fig)

    # Fig. 5: per-scene error curves, one panel per method
    sa = res["scene_avg"]
    scenes = sorted(sa["scene"].unique())
    scol = {s: plt.cm.tab10(i % 10) for i, s in enumerate(scenes)}
    k = len(methods)
    cols = min(k, 3)
    rows = int(math.ceil(k / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False, sharey=True)
    for i, m in enumerate(methods):
        ax = axes[i // cols][i % cols]
        for s in scenes:
            g = sa[(sa["method"] == m) & (sa["scene"] == s)]
            ax.loglog(g["n"], g["D"], "o-", color=scol[s], ms=3, lw=1, label=s)
        ax.set_title(m)
        ax.set_xlabel("n")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel("D")
    axes[0][0].legend(fontsize=7)
    for j in range(k, rows * cols):
        axes[j // cols][j % cols].axis("off")
    fig.tight_layout()
    paths["per_scene"] = os.path.join(out_dir, "per_scene.png")
    fig.savefig(paths["per_scene"], dpi=100)
    plt.close(fig)

    # error against time
    eff = res["efficiency"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for m in methods:
        g = eff[eff["method"] == m]
        ax.loglog(g["time_s"], g["D"], "o-", color=colors[m], ms=4, label=m)
    ax.set_xlabel("time per render / batch [s] (mean over scenes)")
    ax.set_ylabel("D (scene average)")
    ax.set_title("Error against time (lower left is better)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    paths["error_time"] = os.path.join(out_dir, "error_vs_time.png")
    fig.savefig(paths["error_time"], dpi=110)
    plt.close(fig)

    # cost: time against n, per method
    fr = res["frame"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for m in methods:
        g = fr[fr["method"] == m]
        ax.plot(g["n"], g["time_s"], ".", color=colors[m], ms=3, alpha=0.5)
        gm = g.groupby("n")["time_s"].mean()
        ax.plot(gm.index, gm.values, "-", color=colors[m], label=m)
    ax.set_xlabel("light samples n")
    ax.set_ylabel("time [s]")
    ax.set_title("Cost: time per render against samples")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    paths["cost"] = os.path.join(out_dir, "cost.png")
    fig.savefig(paths["cost"], dpi=110)
    plt.close(fig)
    return paths


# ---------------------------------------------------------------------------------- prose


def intro(csv_paths, report_dir):
    return ("Generated by `rectsample-study` (examples/study, docs/study.md) from "
            + ", ".join(f"`{os.path.relpath(p, report_dir)}`" for p in csv_paths) + ".")


def partial_notice(check_text):
    """The banner of a report made with --allow-partial from CSVs that are not the whole grid."""
    return ("> **Partial study: not the whole grid.** This report was made with `--allow-partial` from CSVs "
            "that do not hold every unit of their grid exactly once; its rates, costs, n* and n̂ are those of "
            "the units present and must not be read as the study's. What `rectsample-study report` found:\n>\n"
            + "\n".join("> " + ln if ln.strip() else ">" for ln in ("```\n" + check_text + "\n```").splitlines()))


def reference_note(df, res):
    if "ref_noise_D" not in df.columns or (df["mode"] != "render").all():
        return ("Analytic mode: the exact irradiance of `analytic.hpp` (long double) is the reference; D is the "
                "mean over configurations of the squared relative error.")
    r = df[df["mode"] == "render"]
    noise = r.groupby("scene")["ref_noise_D"].first()
    dmin = r.groupby("scene")["D"].min()
    lines = [f"One reference per scene and seed, common to every method: `{r['ref_method'].iloc[0]}` with "
             f"{int(r['ref_n'].iloc[0])} light samples per point, same size, spp and seed (hence the same hit "
             "points) as the renders. Its noise, as its expected contribution to D (bounded from a check render at a "
             "quarter of its samples, assuming a rate >= 1), against the smallest D measured:", "",
             "| scene | reference noise D | smallest D | ratio |", "|---|---|---|---|"]
    for s in noise.index:
        lines.append(f"| {s} | {noise[s]:.3g} | {dmin[s]:.3g} | {noise[s] / dmin[s]:.3f} |")
    ref_m = r["ref_method"].iloc[0]
    if ref_m in res["conv"].index:
        c = res["conv"].loc[ref_m]
        n_ref = float(r["ref_n"].iloc[0])
        lines += ["", f"Extrapolating the fitted `{ref_m}` curve to n = {int(n_ref)}: D ≈ "
                      f"{c['a'] * n_ref ** -c['b']:.3g} (scene average)."]
    return "\n".join(lines)


def discussion(res):
    conv = res["conv"]
    out = ["**Reading.** "]
    present = [m for m in ("aa", "as", "sr") if m in conv.index]
    if not present:
        out.append("None of the memo's three methods was in this run (only " + ", ".join(conv.index) +
                   "), so the side-by-side table has no 'ours' column yet; rerun when they are registered. ")
    for m in conv.index:
        out.append(f"`{m}` converges at rate {conv.loc[m, 'b']:.3f} "
                   f"({conv.loc[m, 'b_lo']:.3f}, {conv.loc[m, 'b_hi']:.3f}). ")
    out.append("Where ours differ from the memo, the known causes are: our references are common to all methods "
               "(the memo's were per method, which hides bias: AA's bias shows here as a floor and a falling rate); "
               "our D is measured against the same hit points (camera jitter fixed by the seed), so it isolates "
               "light-sampling error; our scenes, image size, spp and renderer differ from RenderMan 18; and the "
               "cost of a light sample here is a small part of a frame that is mostly ray tracing and shading, so "
               "per-sample cost ratios are closer to 1 and noisier on a shared machine.")
    return "".join(out)


def markdown(res, paths, out_dir, meta):
    conv, costs = res["conv"], res["cost"]["costs"]
    base = res["baseline"]
    L = [f"# {meta.get('title', 'Study results')}", ""]
    if meta.get("partial"):
        L += [partial_notice(meta["partial"]), ""]
    L.append(meta.get("intro", ""))
    L.append("")
    L += ["## Run", "", "```", meta.get("command", ""), "```", ""]
    for k, v in meta.get("settings", {}).items():
        L.append(f"- {k}: {v}")
    L.append("")

    L += ["## Convergence (Table 1 analogue)", "",
          "Per method, D averaged over scenes and repeats at each n, then OLS log D = β0 − β1 log n "
          "(95% intervals). `AIC free / rate 1`: the memo's Fig. 6 comparison with β1 fixed at 1.", ""]
    c = conv.reset_index()
    c["a (95%)"] = [f"{r.a:.4g} ({r.a_lo:.4g}, {r.a_hi:.4g})" for r in c.itertuples()]
    c["b (95%)"] = [f"{r.b:.4f} ({r.b_lo:.4f}, {r.b_hi:.4f})" for r in c.itertuples()]
    c["AIC free / rate 1"] = [f"{r.aic_free:.1f} / {r.aic_rate1:.1f}" for r in c.itertuples()]
    L.append(_table(c, ["method", "a (95%)", "b (95%)", "r2", "points", "AIC free / rate 1"],
                    ["method", "a = e^β0 (95%)", "rate b = β1 (95%)", "R²", "points", "AIC free / rate 1"]))
    L += ["", f"![convergence]({os.path.basename(paths['convergence'])})", ""]

    L += ["## Per-scene fits and their spread", ""]
    sp = res["spread"].reset_index()
    L.append(_table(sp, ["method", "scenes", "b_mean", "b_sd", "b_min", "b_max", "a_min", "a_max"],
                    ["method", "scenes", "mean b", "sd b", "min b", "max b", "min a", "max a"]))
    L.append("")
    ps = res["per_scene"].copy()
    ps["b (95%)"] = [f"{r.b:.3f} ({r.b_lo:.3f}, {r.b_hi:.3f})" for r in ps.itertuples()]
    piv = ps.pivot(index="scene", columns="method", values="b (95%)").reset_index()
    L.append(_table(piv, list(piv.columns)))
    L += ["", f"![per scene]({os.path.basename(paths['per_scene'])})", ""]

    cst = res["cost"]
    L += ["## Cost (Table 2 analogue)", "",
          "time ~ n + term groups, all subsets (hierarchical) ranked by BIC; best five:", ""]
    top = pd.DataFrame([{"formula": m["formula"], "BIC": m["bic"], "R²": m["r2"], "params": m["params"]}
                        for m in cst["models"][:5]])
    L.append(_table(top, ["formula", "BIC", "R²", "params"]))
    L += ["", f"Selected: `{cst['best']['formula']}`. Per-sample cost E_ρ[c_m] (the slope in n averaged over "
          f"scenes) and c_m / c_{base}, 95% intervals (delta method):", ""]
    cc = costs.reset_index()
    cc["c [s/sample] (95%)"] = [f"{r.c:.4g} ({r.c_lo:.4g}, {r.c_hi:.4g})" for r in cc.itertuples()]
    cc["ratio (95%)"] = [f"{r.ratio:.3f} ({r.ratio_lo:.3f}, {r.ratio_hi:.3f})" for r in cc.itertuples()]
    L.append(_table(cc, ["method", "c [s/sample] (95%)", "ratio (95%)"],
                    ["method", "c_m [s per light sample per point-set]", f"c_m / c_{base}"]))
    if len(cst["lr"]):
        L += ["", "Likelihood-ratio tests of equal per-sample cost (pairs sharing one slope):", ""]
        L.append(_table(cst["lr"], ["pair", "lr", "df", "p"]))
    L += ["", f"![cost]({os.path.basename(paths['cost'])})", ""]
    sel = cst["best"]["fit"]
    coef = pd.DataFrame({"term": sel.params.index, "estimate": sel.params.values, "se": sel.bse.values,
                         "t": sel.tvalues.values, "p": sel.pvalues.values})
    coef = coef[coef["p"] <= 0.001]
    L += ["<details><summary>Selected model's coefficients with p ≤ 0.001 (as the memo's Table 2)</summary>", ""]
    L.append(_table(coef, ["term", "estimate", "se", "t", "p"]))
    L += ["", "</details>", ""]

    if len(res["n_star"]):
        L += ["## Lemma 4.1: n* for every pair", "",
              "From the fitted a, b and c: prefer the row method to the column method for every n > n* "
              "(∞: never; `*`: the condition holds only on a bounded range, the row method converging more slowly).", ""]
        ns = res["n_star"]
        ms = list(conv.index)
        piv = pd.DataFrame(index=ms, columns=ms, dtype=object)
        for r in ns.itertuples():
            piv.loc[r.prefer, r.over] = _f(r.n_star) + ("" if r.for_all_larger else "*")
        piv = piv.fillna("—").reset_index().rename(columns={"index": "prefer ↓ over →"})
        L.append(_table(piv, list(piv.columns)))
        L.append("")
    if len(res["pref"]):
        L += [f"## Sec. 7 test: n̂ (α = {res['alpha']})", "",
              f"H0: r_n = D_m,n / D_{base},n ≥ c with c = (c_{base} / c_m)^b_{base}; one-sided p from the joint OLS "
              f"of log D on method × log n; n̂ = first n with p < α.", ""]
        L.append(_table(res["pref"], ["method", "vs", "c_threshold", "n_hat", "p_at_max_n"],
                        ["method", "vs", "c", "n̂", "p at n = 4096"]))
        if "ratios" in paths:
            L += ["", f"![ratios]({os.path.basename(paths['ratios'])})", ""]

    L += ["## Efficiency: error × time", ""]
    eff = res["efficiency"].copy()
    piv = eff.pivot(index="n", columns="method", values="D_x_time").reset_index()
    L.append(_table(piv, list(piv.columns)))
    L += ["", f"![error vs time]({os.path.basename(paths['error_time'])})", ""]

    if meta.get("reference"):
        L += ["## References and their noise", "", meta["reference"], ""]

    L += ["## Side by side with the memo", ""]
    rows = []
    for m in ("aa", "as", "sr"):
        mm = MEMO[m]
        ours = conv.loc[m] if m in conv.index else None
        pref = res["pref"].set_index("method") if len(res["pref"]) else pd.DataFrame()
        rows.append({
            "method": m,
            "memo b": _f(mm["b"], 4), "ours b (95%)": f"{ours.b:.3f} ({ours.b_lo:.3f}, {ours.b_hi:.3f})" if ours is not None else "not run",
            "memo c/c_AA": _f(mm["ratio"], 4),
            "ours c/c_base": (f"{costs.loc[m, 'ratio']:.3f} ({costs.loc[m, 'ratio_lo']:.3f}, {costs.loc[m, 'ratio_hi']:.3f})"
                              if m in costs.index else "not run"),
            "memo n̂ vs AA": _f(mm["n_hat"]) if mm["n_hat"] else "—",
            "ours n̂": _f(pref.loc[m, "n_hat"]) if m in pref.index else ("baseline" if m == base else "not run"),
        })
    L.append(_table(pd.DataFrame(rows), list(rows[0].keys())))
    L += ["", meta.get("discussion", ""), ""]
    path = os.path.join(out_dir, meta.get("name", "report") + ".md")
    with open(path, "w") as f:
        f.write("\n".join(L))
    return path


def write_report(res, out_dir, meta):
    prefix = meta.get("name", "report")
    paths = figures(res, os.path.join(out_dir))
    # figures are named per report so that several reports can share docs/results/
    renamed = {}
    for k, p in paths.items():
        q = os.path.join(out_dir, f"{prefix}-{os.path.basename(p)}")
        os.replace(p, q)
        renamed[k] = q
    return markdown(res, renamed, out_dir, meta)
