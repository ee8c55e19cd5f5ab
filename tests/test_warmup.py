"""The kernel warm-up (primsel.warmup): what it covers and how it refuses a bad group."""

import pytest

from primsel.motion.domain import DOMAIN_SECTIONS
from primsel.warmup import WARM_GROUPS, warm


def test_every_registered_domain_is_warmed():
    warmed = {cfg["domain"] for cfgs in WARM_GROUPS.values() for cfg in cfgs}
    assert warmed == set(DOMAIN_SECTIONS)
    # the n-link forms too: some arm has more than the paper's 4 links
    arms = [c.get("arm", {}) for cfgs in WARM_GROUPS.values() for c in cfgs]
    assert any(a.get("n_links", 4) != 4 for a in arms)


def test_an_unknown_group_is_refused_by_name():
    with pytest.raises(ValueError, match="'nope'"):
        warm(["arm", "nope"])
