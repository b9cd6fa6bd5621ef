"""The memo's analysis (secs. 4, 6, 7) with statsmodels: convergence, cost, Lemma 4.1, n-hat, efficiency.

Input: one row per render (or per analytic batch) with columns scene, method, n, repeat, D, time_s.
"""
import itertools
import math
import warnings

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf
from scipy import stats

ALPHA = 0.05


def per_render_frame(df):
    """The study CSV (render or analytic mode) -> one row per (scene, method, n, repeat): D, time_s."""
    df = df.copy()
    if (df["mode"] == "analytic").any():
        a = df[df["mode"] == "analytic"].copy()
        a["rel_error"] = pd.to_numeric(a["rel_error"], errors="coerce")
        a["time_ns"] = pd.to_numeric(a["time_ns"], errors="coerce")
        a["sq"] = a["rel_error"] ** 2
        g = a.groupby(["scene", "method", "n", "repeat"], as_index=False).agg(
            D=("sq", "mean"), time_s=("time_ns", lambda s: s.sum() * 1e-9), configs=("sq", "size"))
        g["ref_noise_D"] = 0.0
        return g
    r = df[df["mode"] == "render"].copy()
    for c in ("D", "render_s", "ref_noise_D", "l2", "rel_mse"):
        r[c] = pd.to_numeric(r[c], errors="coerce")
    r["time_s"] = r["render_s"]
    return r[["scene", "method", "n", "repeat", "D", "l2", "rel_mse", "time_s", "ref_noise_D"]].copy()


# ---------------------------------------------------------------------------------- convergence


def fit_power_law(n, D):
    """OLS of log D = b0 - b1 log n: (a = e^b0, b = b1) with 95% intervals, and the fit."""
    d = pd.DataFrame({"logn": np.log(np.asarray(n, float)), "logD": np.log(np.asarray(D, float))})
    d = d[np.isfinite(d["logD"])]
    fit = smf.ols("logD ~ logn", data=d).fit()
    ci = fit.conf_int(ALPHA)
    out = {
        "b0": fit.params["Intercept"], "b0_lo": ci.loc["Intercept", 0], "b0_hi": ci.loc["Intercept", 1],
        "b": -fit.params["logn"], "b_lo": -ci.loc["logn", 1], "b_hi": -ci.loc["logn", 0],
        "r2": fit.rsquared, "points": int(fit.nobs),
    }
    out["a"], out["a_lo"], out["a_hi"] = math.exp(out["b0"]), math.exp(out["b0_lo"]), math.exp(out["b0_hi"])
    # the memo's Fig. 6 comparison: the same fit with the rate fixed at 1
    unit = smf.ols("I(logD + logn) ~ 1", data=d).fit()
    out["aic_free"], out["aic_rate1"] = fit.aic, unit.aic
    return out, fit


def convergence(frame):
    """Table 1 analogue: per method, D averaged over scenes (and repeats) at each n, then fitted."""
    avg = frame.groupby(["method", "n"], as_index=False)["D"].mean()
    rows, fits = [], {}
    for m, g in avg.groupby("method", sort=False):
        res, fit = fit_power_law(g["n"], g["D"])
        res["method"] = m
        rows.append(res)
        fits[m] = fit
    return pd.DataFrame(rows).set_index("method"), avg, fits


def per_scene_convergence(frame):
    avg = frame.groupby(["method", "scene", "n"], as_index=False)["D"].mean()
    rows = []
    for (m, s), g in avg.groupby(["method", "scene"]):
        if g["n"].nunique() < 3:
            continue
        res, _ = fit_power_law(g["n"], g["D"])
        rows.append(dict(res, method=m, scene=s))
    per = pd.DataFrame(rows)
    spread = per.groupby("method").agg(b_mean=("b", "mean"), b_sd=("b", "std"), b_min=("b", "min"),
                                       b_max=("b", "max"), a_min=("a", "min"), a_max=("a", "max"),
                                       scenes=("b", "size"))
    return per, spread, avg


# ---------------------------------------------------------------------------------- cost

COST_TERMS = ["C(scene)", "C(method)", "n:C(method)", "n:C(scene)", "n:C(method):C(scene)"]


def cost_model_selection(frame):
    """BIC all-subsets over the term groups of time ~ n + ..., as the memo's sec. 6."""
    d = frame[["time_s", "n", "method", "scene"]].dropna().copy()
    d["n"] = d["n"].astype(float)
    models = []
    groups = [t for t in COST_TERMS if (d["method"].nunique() > 1 or "method" not in t)
              and (d["scene"].nunique() > 1 or "scene" not in t)]
    for k in range(len(groups) + 1):
        for terms in itertools.combinations(groups, k):
            if "n:C(method):C(scene)" in terms and not ("n:C(method)" in terms and "n:C(scene)" in terms):
                continue  # keep the hierarchy: no three-way term without both two-way ones
            formula = "time_s ~ " + " + ".join(("n",) + terms)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                fit = smf.ols(formula, data=d).fit()
            models.append({"formula": formula, "terms": terms, "bic": fit.bic, "aic": fit.aic, "r2": fit.rsquared,
                           "params": len(fit.params), "fit": fit})
    models.sort(key=lambda r: r["bic"])
    return models, d


def per_sample_costs(fit, methods, scenes, baseline):
    """E_rho[c_m] = the slope in n for method m averaged over the scenes, from the fitted model: the
    mean over scenes of the design rows x(n=1, m, s) - x(n=0, m, s) (built by patsy from the model's
    own design, so any set of terms works) times the coefficients. Intervals from statsmodels'
    t_test; the ratios c_m / c_baseline by the delta method on the same covariance (95%)."""
    import patsy
    info = fit.model.data.design_info

    def rows(nv, m):
        new = pd.DataFrame({"n": [float(nv)] * len(scenes), "method": [m] * len(scenes), "scene": list(scenes),
                            "time_s": [0.0] * len(scenes)})
        return np.asarray(patsy.build_design_matrices([info], new)[0])

    beta, cov = fit.params.values, fit.cov_params().values
    V = {m: (rows(1, m) - rows(0, m)).mean(axis=0) for m in methods}
    c = {m: float(V[m] @ beta) for m in methods}
    out = []
    z = stats.norm.ppf(1 - ALPHA / 2)
    for m in methods:
        tt = fit.t_test(V[m][None, :])
        ci = np.asarray(tt.conf_int(ALPHA)).ravel()
        cb = c[baseline]
        g = V[m] / cb - V[baseline] * c[m] / cb ** 2  # gradient of c_m / c_b
        se_r = float(np.sqrt(max(g @ cov @ g, 0.0)))
        r = c[m] / cb
        out.append({"method": m, "c": c[m], "c_se": float(np.asarray(tt.sd).ravel()[0]), "c_lo": ci[0],
                    "c_hi": ci[1], "ratio": r, "ratio_lo": r - z * se_r, "ratio_hi": r + z * se_r})
    return pd.DataFrame(out).set_index("method")


def lr_equal_slopes(d, selected_terms, methods):
    """Likelihood-ratio tests, for each pair of methods, of equal per-sample cost: the full model
    (the BIC choice, with n:method forced in) against the one where the pair shares its n slope."""
    terms = list(selected_terms)
    if "n:C(method)" not in terms:
        terms.append("n:C(method)")
    terms = [t for t in terms if t != "n:C(method):C(scene)"]  # pairwise merge needs a plain slope per method
    full = smf.ols("time_s ~ " + " + ".join(["n"] + terms), data=d).fit()
    rows = []
    for m1, m2 in itertools.combinations(methods, 2):
        e = d.copy()
        e["mslope"] = e["method"].where(~e["method"].isin([m1, m2]), f"{m1}={m2}")
        rterms = ["n:C(mslope)" if t == "n:C(method)" else t for t in terms]
        restricted = smf.ols("time_s ~ " + " + ".join(["n"] + rterms), data=e).fit()
        lr, p, df = full.compare_lr_test(restricted)
        rows.append({"pair": f"{m1} vs {m2}", "lr": lr, "df": df, "p": p})
    return pd.DataFrame(rows), full


def cost(frame, baseline):
    models, d = cost_model_selection(frame)
    best = models[0]
    methods = list(dict.fromkeys(frame["method"]))
    scenes = sorted(frame["scene"].unique())
    fit_for_c = best["fit"]
    if "n:C(method)" not in best["terms"]:
        # BIC found no difference in per-sample cost: the ratios are then 1 by selection; we still
        # report the model with the n:method term so that the intervals say how close to 1.
        terms = tuple(t for t in best["terms"] if t != "n:C(method):C(scene)") + ("n:C(method)",)
        fit_for_c = smf.ols("time_s ~ " + " + ".join(("n",) + terms), data=d).fit()
    costs = per_sample_costs(fit_for_c, methods, scenes, baseline)
    lr = lr_equal_slopes(d, best["terms"], methods)[0] if len(methods) > 1 else pd.DataFrame()
    return {"models": models, "best": best, "costs": costs, "lr": lr, "fit_for_c": fit_for_c}


# ---------------------------------------------------------------------------------- Lemma 4.1


def lemma_gap(n, a1, b1, a2, b2, c1, c2):
    """log LHS - log RHS of Lemma 4.1's condition D1/D2 <= ((n-1)/n)^b1 (c2/c1)^b2 (<= 0: holds)."""
    n = np.asarray(n, float)
    with np.errstate(divide="ignore"):
        return (math.log(a1 / a2) + (b2 - b1) * np.log(n) - b1 * np.log1p(-1.0 / n) - b2 * math.log(c2 / c1))


def n_star(a1, b1, a2, b2, c1, c2, n_max=1 << 40):
    """Lemma 4.1's n* = inf{n >= 1 integer : condition holds} (inf of the empty set = inf), for
    D_i = a_i n^-b_i, C_i = c_i n. Also whether the condition then holds for every n > n*."""
    def ok(n):
        return lemma_gap(n, a1, b1, a2, b2, c1, c2) <= 0

    if b1 >= b2:
        # the gap decreases in n (b2 - b1 <= 0, -b1 log(1 - 1/n) decreasing): find the boundary
        if not ok(n_max):
            return math.inf, True
        lo, hi = 1, 2
        while not ok(hi):
            lo, hi = hi, hi * 2
        if ok(lo):
            return lo, True
        while hi - lo > 1:  # ok(hi), not ok(lo)
            mid = (lo + hi) // 2
            lo, hi = (lo, mid) if ok(mid) else (mid, hi)
        return hi, True
    # b1 < b2: method 1 converges more slowly; the gap is convex in log n and -> +inf, so the
    # set is a bounded interval (possibly empty): find its left end from the gap's minimum.
    # d/dt [(b2-b1) t - b1 log(1 - e^-t)] = (b2 - b1) - b1 / (e^t - 1) = 0
    t_min = math.log1p(b1 / (b2 - b1))
    n_min = max(2, int(math.floor(math.exp(t_min))))
    cand = [k for k in (n_min - 1, n_min, n_min + 1) if k >= 1]
    best = min(cand, key=lambda k: lemma_gap(k, a1, b1, a2, b2, c1, c2))
    if not ok(best):
        return math.inf, False
    lo, hi = 1, best
    if ok(lo):
        return lo, False
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi, False


def n_star_brute(a1, b1, a2, b2, c1, c2, n_max):
    n = np.arange(1, n_max + 1)
    hit = np.nonzero(lemma_gap(n, a1, b1, a2, b2, c1, c2) <= 0)[0]
    return int(n[hit[0]]) if len(hit) else math.inf


def n_star_table(conv, costs):
    rows = []
    for m1, m2 in itertools.permutations(conv.index, 2):
        ns, forall = n_star(conv.loc[m1, "a"], conv.loc[m1, "b"], conv.loc[m2, "a"], conv.loc[m2, "b"],
                            costs.loc[m1, "c"], costs.loc[m2, "c"])
        rows.append({"prefer": m1, "over": m2, "n_star": ns, "for_all_larger": forall})
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------- sec. 7 test


def ratio_test(avg, m, base, c_threshold, n_grid, alpha=ALPHA):
    """The memo's sec. 7 test of H0: r_n = D_m,n / D_base,n >= c against r_n < c, for each n.

    One OLS on the scene-averaged log D of both methods, log D ~ method * log n; log r_n is the
    linear contrast (method) + (method:log n) log n, whose estimate and standard error come from
    statsmodels' t_test; the one-sided p-value is the t distribution's cdf of
    (log r^_n - log c) / se. n^ = the first n of the grid with p < alpha.
    """
    d = avg[avg["method"].isin([m, base])].copy()
    d["logD"] = np.log(d["D"])
    d["logn"] = np.log(d["n"].astype(float))
    d["is_m"] = (d["method"] == m).astype(float)
    fit = smf.ols("logD ~ logn + is_m + is_m:logn", data=d).fit()
    names = list(fit.params.index)
    L = np.zeros((len(n_grid), len(names)))
    L[:, names.index("is_m")] = 1
    L[:, names.index("is_m:logn")] = np.log(np.asarray(n_grid, float))
    tt = fit.t_test(L)
    est = np.asarray(tt.effect).ravel()
    se = np.asarray(tt.sd).ravel()
    tstat = (est - math.log(c_threshold)) / se
    p = stats.t.cdf(tstat, fit.df_resid)
    res = pd.DataFrame({"n": n_grid, "log_r": est, "se": se, "r": np.exp(est), "p": p})
    hit = np.nonzero(p < alpha)[0]
    n_hat = int(n_grid[hit[0]]) if len(hit) else math.inf
    return res, n_hat, fit


def preference_tests(avg, conv, costs, baseline, n_max=4096, alpha=ALPHA):
    """For every method vs the baseline: c = (c_base / c_m)^b_base (memo: c_AS = 1, c_SR = .93)."""
    n_grid = np.arange(1, n_max + 1)
    out, curves = [], {}
    for m in conv.index:
        if m == baseline:
            continue
        c_thr = (costs.loc[baseline, "c"] / costs.loc[m, "c"]) ** conv.loc[baseline, "b"]
        res, n_hat, _ = ratio_test(avg, m, baseline, c_thr, n_grid, alpha)
        curves[m] = (res, c_thr)
        out.append({"method": m, "vs": baseline, "c_threshold": c_thr, "n_hat": n_hat,
                    "p_at_max_n": float(res["p"].iloc[-1])})
    return pd.DataFrame(out), curves


# ---------------------------------------------------------------------------------- efficiency


def efficiency(frame):
    """Error x time per method and n (lower is better): the scene-averaged D times the mean time."""
    g = frame.groupby(["method", "n"], as_index=False).agg(D=("D", "mean"), time_s=("time_s", "mean"))
    g["D_x_time"] = g["D"] * g["time_s"]
    return g


def analyse(df, baseline=None, alpha=ALPHA, n_max=4096):
    frame = per_render_frame(df)
    methods = list(dict.fromkeys(frame["method"]))
    if baseline is None or baseline not in methods:
        baseline = "aa" if "aa" in methods else methods[0]
    conv, avg, fits = convergence(frame)
    per, spread, scene_avg = per_scene_convergence(frame)
    result = {"frame": frame, "baseline": baseline, "methods": methods, "conv": conv, "avg": avg,
              "conv_fits": fits, "per_scene": per, "spread": spread, "scene_avg": scene_avg,
              "efficiency": efficiency(frame), "alpha": alpha}
    result["cost"] = cost(frame, baseline)
    costs = result["cost"]["costs"]
    result["n_star"] = n_star_table(conv, costs) if len(methods) > 1 else pd.DataFrame()
    if len(methods) > 1:
        result["pref"], result["pref_curves"] = preference_tests(avg, conv, costs, baseline, n_max, alpha)
    else:
        result["pref"], result["pref_curves"] = pd.DataFrame(), {}
    return result
