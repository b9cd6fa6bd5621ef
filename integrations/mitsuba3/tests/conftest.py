import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
import rectsample_mitsuba as rm  # noqa: E402

VARIANTS = rm.variants()
if "llvm_ad_rgb" not in VARIANTS:
    print("rectsample: llvm_ad_rgb not built or no LLVM >= 16 (DRJIT_LIBLLVM_PATH): only scalar_rgb is tested")


@pytest.fixture(params=VARIANTS)
def variant(request):
    rm.use(request.param)
    return request.param
