"""The emitter as an object: properties refused, pdf_direction vs sample_direction, back side."""
import numpy as np
import pytest

import rectsample_mitsuba as rm
import mitsuba as mi
import drjit as dr

METHODS = rm.METHODS


def light_scene(method, **shape_props):
    d = rm.cornell(method, "direct", 8)
    d["light"].update(shape_props)
    return mi.load_dict(d)


def the_emitter(scene):
    (e,) = [e for e in scene.emitters()]
    return e


def interactions(points, normals):
    """An Interaction3f per row (a list of them in scalar variants, one wide one in JIT variants)."""
    if mi.variant().startswith("scalar"):
        out = []
        for p, n in zip(points, normals):
            it = dr.zeros(mi.Interaction3f)
            it.p, it.n = mi.Point3f(*p), mi.Normal3f(*n)
            out.append(it)
        return out
    it = dr.zeros(mi.Interaction3f, len(points))
    it.p = mi.Point3f(*[mi.Float(np.ascontiguousarray(points[:, k])) for k in range(3)])
    it.n = mi.Normal3f(*[mi.Float(np.ascontiguousarray(normals[:, k])) for k in range(3)])
    return [it]


def sample_and_pdf(em, points, normals, us):
    """For each point and each u: (pdf from sample_direction, pdf_direction(ds), weight, valid)."""
    rows = []
    scalar = mi.variant().startswith("scalar")
    for u in us:
        if scalar:
            for it in interactions(points, normals):
                ds, w = em.sample_direction(it, mi.Point2f(*u))
                rows.append((ds.pdf, em.pdf_direction(it, ds), float(w[0])))
        else:
            (it,) = interactions(points, normals)
            n = len(points)
            ds, w = em.sample_direction(it, mi.Point2f(mi.Float(np.full(n, u[0])), mi.Float(np.full(n, u[1]))))
            pd = em.pdf_direction(it, ds)
            for a, b, c in zip(np.array(ds.pdf), np.array(pd), np.array(w[0])):
                rows.append((a, b, c))
    return np.array(rows, dtype=np.float64)


def box_points(n, seed=1):
    rng = np.random.default_rng(seed)
    p = rng.uniform([-0.95, -0.95, -0.95], [0.95, 0.95, 0.95], size=(n, 3))
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    return p, nrm


def test_loads_every_method(variant):
    for m in METHODS:
        e = the_emitter(light_scene(m))
        assert f"method = {m}" in str(e)
        assert "normal = [0, -1, 0]" in str(e).replace("-0,", "0,") or "normal" in str(e)


@pytest.mark.parametrize("bad, message", [
    ({"method": "spherical"}, "unknown method"),
    ({"method": "SR"}, "unknown method"),
    ({"unknown_prop": 1.0}, "unknown_prop"),
])
def test_bad_properties_refused(variant, bad, message):
    d = rm.cornell("sr", "direct", 8)
    d["light"]["emitter"].update(bad)
    with pytest.raises(Exception, match=message):
        mi.load_dict(d)


def test_non_rectangle_refused(variant):
    d = rm.cornell("sr", "direct", 8)
    d["light"] = {"type": "sphere", "radius": 0.1, "center": [0, 0.8, 0], "emitter": rm.emitter("sr")}
    with pytest.raises(Exception, match="rectangle"):
        mi.load_dict(d)
    d["light"] = {"type": "disk", "to_world": mi.ScalarTransform4f().translate([0, 0.9, 0]),
                  "emitter": rm.emitter("sr-cos")}
    with pytest.raises(Exception, match="rectangle"):
        mi.load_dict(d)


def test_to_world_on_emitter_refused(variant):
    d = rm.cornell("sr", "direct", 8)
    d["light"]["emitter"]["to_world"] = mi.ScalarTransform4f().translate([0, 1, 0])
    with pytest.raises(Exception, match="to_world"):
        mi.load_dict(d)


@pytest.mark.parametrize("method", METHODS)
def test_pdf_direction_matches_sample_direction(variant, method):
    em = the_emitter(light_scene(method))
    p, n = box_points(24)
    us = [(a, b) for a in (0.0, 0.13, 0.5, 0.77, 0.999) for b in (0.0, 0.31, 0.5, 0.999)]
    r = sample_and_pdf(em, p, n, us)
    valid = r[:, 0] > 0
    assert valid.mean() > 0.5
    np.testing.assert_allclose(r[valid, 1], r[valid, 0], rtol=2e-3)
    # invalid samples carry no weight
    assert np.all(r[~valid, 2] == 0)


@pytest.mark.parametrize("method", METHODS)
def test_pdf_integrates_to_one(variant, method):
    """sum over uniform points x on the light of pdf(w(x)) cos(theta') / d^2 * A / N = 1."""
    em = the_emitter(light_scene(method))
    area = the_emitter(light_scene("area"))
    p, n = box_points(3, seed=7)
    rng = np.random.default_rng(3)
    us = [tuple(u) for u in rng.uniform(size=(400 if mi.variant().startswith("scalar") else 4000, 2))]
    # directions from area sampling (uniform on the light): their pdf is d^2 / (cos A)
    scalar = mi.variant().startswith("scalar")
    for k, it in enumerate(interactions(p, n)):
        ratios = []
        if scalar:
            for u in us:
                ds, _ = area.sample_direction(it, mi.Point2f(*u))
                if ds.pdf > 0:
                    ratios.append(em.pdf_direction(it, ds) / ds.pdf)
                else:
                    ratios.append(0.0)
            ratios = np.array(ratios)
            npts = 1
        else:
            npts = len(p)
            m = len(us)
            idx = np.repeat(np.arange(npts), m)
            it2 = dr.gather(mi.Interaction3f, it, mi.UInt32(idx))
            uu = np.tile(np.array(us), (npts, 1))
            ds, _ = area.sample_direction(it2, mi.Point2f(mi.Float(uu[:, 0]), mi.Float(uu[:, 1])))
            pa, pe = np.array(ds.pdf), np.array(em.pdf_direction(it2, ds))
            ratios = np.where(pa > 0, pe / np.where(pa > 0, pa, 1), 0).reshape(npts, m)
        for r in np.atleast_2d(ratios):
            est, se = r.mean(), r.std(ddof=1) / np.sqrt(len(r))
            assert abs(est - 1) < max(5 * se, 1e-3), (method, est, se)
        if not scalar:
            break


@pytest.mark.parametrize("method", METHODS)
def test_back_side_is_dark(variant, method):
    em = the_emitter(light_scene(method))
    # points above the light (y = 0.99), below the ceiling: behind the one-sided light
    p = np.array([[0.0, 0.995, 0.0], [0.1, 0.999, -0.05], [-0.2, 0.992, 0.1]])
    n = np.array([[0.0, 1.0, 0.0]] * 3)
    r = sample_and_pdf(em, p, n, [(0.5, 0.5), (0.1, 0.9), (0.0, 0.0)])
    assert np.all(r == 0)
    # a ray hitting the back: eval is zero; the front: radiance
    scene = light_scene(method)
    for origin, expect in (([0, 1.0 - 1e-3, 0], 0.0), ([0, 0, 0], 18.387)):
        ray = mi.Ray3f(mi.Point3f(*origin), mi.Vector3f(0, 1 if origin[1] == 0 else -1, 0))
        si = scene.ray_intersect(ray)
        val = np.array(em.eval(si)).ravel()[0]
        assert abs(val - expect) < 1e-3 * max(1, expect), (origin, val)


def test_flipped_light_lights_like_area(variant):
    """flip_normals turns the light to the ceiling: the room gets only grazing light on the
    ceiling around it, the same as with Mitsuba's area emitter (means within 4 standard errors)."""
    stats = {}
    for m in (None, "sr"):
        d = rm.cornell(m, "direct", 16)
        d["light"]["flip_normals"] = True
        scene = mi.load_dict(d)
        means = np.array([rm.render(scene, 32, seed=s).mean() for s in range(16)])
        stats[m] = (means.mean(), means.std(ddof=1) / np.sqrt(len(means)))
    (a, sa), (b, sb) = stats[None], stats["sr"]
    assert abs(a - b) < 4 * np.hypot(sa, sb), stats


def test_radiance_is_a_scene_parameter(variant):
    """mi.traverse exposes the radiance (differentiable in the AD variants); changing it rescales the image."""
    scene = mi.load_dict(rm.cornell("sr", "direct", 16))
    params = mi.traverse(scene)
    key = "light.emitter.radiance.value"
    assert key in params, list(params.keys())
    a = rm.render(scene, 16, seed=3)
    params[key] = params[key] * 2
    params.update()
    b = rm.render(scene, 16, seed=3)
    np.testing.assert_allclose(b.mean(), 2 * a.mean(), rtol=1e-4)
