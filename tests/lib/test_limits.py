"""armtraj.limits (the package): one name, one home; the split modules are tested in test_limits_<module>.py."""

import importlib

import pytest

import armtraj
import armtraj.limits as limits

MODULES = ("types", "peaks", "check", "motion")


def test_every_public_name_is_the_object_of_exactly_one_submodule():
    homes = {m: importlib.import_module(f"armtraj.limits.{m}") for m in MODULES}
    for name in limits.__all__:
        obj = getattr(limits, name)
        defining = [m for m, mod in homes.items() if name in getattr(mod, "__dict__", {})
                    and getattr(mod, name) is obj and getattr(obj, "__module__", f"armtraj.limits.{m}")
                    == f"armtraj.limits.{m}"]
        assert len(defining) == 1, (name, defining)


@pytest.mark.parametrize("name", ["Limits", "check_limits", "check_motion", "profile_peaks", "LimitReport"])
def test_the_top_level_names_are_the_packages_own(name):
    assert getattr(armtraj, name) is getattr(limits, name)
