"""The architecture registry and the named layouts: sizes derived from blocks, consider blocks,
slot vectors, and the rules an entry must satisfy."""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav.registry import BLOCKS, IMU_BLOCKS, Architecture


@pytest.mark.parametrize("name", registry.names())
def test_layout_is_derived_from_the_blocks(name):
    a = registry.get(name)
    lay = a.layout()
    assert lay.n == a.n == sum(BLOCKS[b].size for b in a.filter_blocks)
    assert lay.labels[: L.NAV] == L.NAV_NAMES and len(set(lay.labels)) == lay.n
    slots = lay.slots()
    for b in a.filter_blocks:
        sl = lay.block(b)
        assert lay.labels[sl] == BLOCKS[b].labels
        if BLOCKS[b].slot is not None:
            assert slots[BLOCKS[b].slot] == sl.start
    absent = [b for b in BLOCKS.values() if b.slot is not None and b.name not in a.filter_blocks]
    assert all(slots[b.slot] == -1 for b in absent)
    mask = lay.consider_mask()
    assert mask.sum() == sum(BLOCKS[b].size for b in a.consider)


def test_consider_blocks_are_the_unestimated_imu_errors():
    """Strapdown filters carry every IMU error block (estimated or consider); the thesis'
    carries none of them."""
    for name in registry.names("strapdown"):
        a = registry.get(name)
        assert set(IMU_BLOCKS) <= set(a.filter_blocks)
        assert set(a.consider) == set(IMU_BLOCKS) - set(a.blocks)
        for b in IMU_BLOCKS:
            assert a.has(b) and a.estimates(b) == (b in a.blocks)
    for name in registry.names("thesis"):
        a = registry.get(name)
        assert a.consider == () and a.n == 12 and a.blocks == ("nav", "rates")


def test_accel_scale_is_a_consider_block_of_every_strapdown_filter():
    """The lift-axis column of M_a is carried by every strapdown filter, estimated by none, and
    frozen from t = 0 whatever the outage time; the other consider blocks from the outage."""
    for name in registry.names("strapdown"):
        a = registry.get(name)
        assert "accel_scale" in a.consider
        idx, tc = a.layout().consider_times(60.0)
        sa = a.layout().block("accel_scale")
        assert list(idx[np.isneginf(tc)]) == list(range(sa.start, sa.stop))
        assert np.all(tc[~np.isneginf(tc)] == 60.0)
        assert len(idx) == a.layout().consider_mask().sum()


def test_full_is_everything_promised():
    """``full`` (a fixed name studies rely on) = airspeed + altimeter + bias + wind + mag."""
    f = registry.get("full")
    for b in ("gyro_bias", "accel_bias", "wind", "baro_bias"):
        assert f.estimates(b), b
    for r in ("force", "air", "baro", "mag", "gps"):
        assert f.uses(r), r
    assert f.consider == registry.ALWAYS_CONSIDER
    assert registry.get("baseline").consider == IMU_BLOCKS


def test_names_labels_and_references():
    assert registry.all_names()[:2] == ("ins", "floor")
    assert set(registry.names("thesis")) == {
        "thesis_baseline", "thesis_airspeed", "thesis_altimeter", "thesis_airspeed_altimeter",
    }  # fmt: skip
    assert registry.label("ins") == "INS alone" and registry.label("full") == "Full"
    with pytest.raises(ValueError, match="unknown architecture 'nope'.*full"):
        registry.get("nope")


@pytest.mark.parametrize(
    "kw,msg",
    [
        ({"blocks": ("wind",)}, "first block"),
        ({"blocks": ("nav", "turbo")}, "unknown block"),
        ({"rows": ("force", "sonar")}, "unknown strapdown row"),
        ({"formulation": "magic"}, "unknown formulation"),
    ],
)
def test_a_bad_entry_is_refused(kw, msg):
    base = dict(name="x", formulation="strapdown", blocks=("nav",), rows=("force",), label="X",
                description="")  # fmt: skip
    with pytest.raises(ValueError, match=msg):
        Architecture(**(base | kw))


def test_layout_constants_match_their_names():
    assert L.MEAS_NAMES[L.M_AIR : L.M_AIR + 3] == ("tas", "alpha", "beta")
    assert L.MEAS_NAMES[L.M_GPS] == "gps_lat" and L.M_MAX == 16
    assert L.TUNE_NAMES[L.T_WINDK] == "wind_sigma2_k" and len(L.TUNE_NAMES) == L.N_TUNE
    assert L.BLOCK_SLOTS[L.B_WIND] == "wind"
    assert np.all([registry.BLOCKS[n].slot == i for i, n in enumerate(L.BLOCK_SLOTS)])


def test_architecture_page_shows_the_registry():
    """docs/ARCHITECTURE.md embeds the registry tables; regenerate them with
    ``python -m man_sim.nav.registry`` when an entry changes."""
    from pathlib import Path

    page = (Path(__file__).resolve().parent.parent / "docs" / "ARCHITECTURE.md").read_text()
    body = page.split("<!-- registry:begin -->\n", 1)[1].split("<!-- registry:end -->", 1)[0]
    assert body == registry.markdown_table() + "\n" + registry.blocks_table()
