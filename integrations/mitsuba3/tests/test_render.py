"""Rendered brightness: every method against Mitsuba's own `area` emitter.

Cornell box (mi.cornell_box(), 24 x 24, box filter), integrators `direct` and `path`
(max_depth 4), in every built variant. Two comparisons of image means over seeds:
  * against a high-spp `area` reference rendered with other seeds (unpaired): within 4
    combined standard errors, measured from the seeds' spread; the pixels that see the light
    itself are left out (their noise is the camera's footprint on the light's edge, the same
    for every emitter, and would hide everything else);
  * against `area` at the same seeds (paired: the camera rays are then the same and only the
    light sampling differs): the mean per-seed difference within 4 of its standard errors.
"""
import numpy as np
import pytest

import rectsample_mitsuba as rm
import mitsuba as mi

SIZE = 24
SEEDS = 12
REF_SPP = {"direct": 256, "path": 128}
SPP = {"direct": 32, "path": 16}
_cache = {}


def renders(method, integrator, spp, seed0):
    key = (mi.variant(), method, integrator, spp, seed0)
    if key not in _cache:
        scene = mi.load_dict(rm.cornell(method, integrator, SIZE))
        _cache[key] = np.array([rm.render(scene, spp, seed=seed0 + s) for s in range(SEEDS)])
    return _cache[key]


def room_mask(variant, integrator):
    ref = renders(None, integrator, REF_SPP[integrator], 1000).mean(axis=0).mean(axis=2)
    return ref < 2.0  # the light itself has radiance ~13; the room is below 1


def mean_se(x):
    return x.mean(), x.std(ddof=1) / np.sqrt(len(x))


@pytest.mark.parametrize("integrator", ["direct", "path"])
@pytest.mark.parametrize("method", rm.METHODS)
def test_mean_matches_area_reference(variant, integrator, method):
    room = room_mask(variant, integrator)
    ref_imgs = renders(None, integrator, REF_SPP[integrator], 1000)
    imgs = renders(method, integrator, SPP[integrator], 0)
    assert np.isfinite(imgs).all() and (imgs >= 0).all()
    ref, ref_se = mean_se(ref_imgs[:, room].mean(axis=(1, 2)))
    m, se = mean_se(imgs[:, room].mean(axis=(1, 2)))
    z = (m - ref) / np.hypot(se, ref_se)
    print(f"\n{variant} {integrator} {method}: room mean {m:.5f} +- {se:.5f}, "
          f"area reference {ref:.5f} +- {ref_se:.5f}, z = {z:+.2f}")
    assert abs(z) < 4
    for c in range(3):  # each colour channel
        rc, rcs = mean_se(ref_imgs[:, room, c].mean(axis=1))
        mc, mcs = mean_se(imgs[:, room, c].mean(axis=1))
        assert abs(mc - rc) < 4 * np.hypot(mcs, rcs), (c, mc, rc)


@pytest.mark.parametrize("integrator", ["direct", "path"])
@pytest.mark.parametrize("method", rm.METHODS)
def test_mean_matches_area_paired(variant, integrator, method):
    a = renders(None, integrator, SPP[integrator], 0).mean(axis=(1, 2, 3))
    b = renders(method, integrator, SPP[integrator], 0).mean(axis=(1, 2, 3))
    d, se = mean_se(b - a)
    print(f"\n{variant} {integrator} {method} - area (same seeds): {d:+.2e} +- {se:.2e} (mean {a.mean():.5f})")
    assert abs(d) < 4 * se + 1e-6 * a.mean()
