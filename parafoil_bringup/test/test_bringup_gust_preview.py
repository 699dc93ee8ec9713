"""benchmarks/gust_preview.py --known-above: the guidance's wind is the preview above the height and
the known mean profile below it, and a bad list of heights is a clear argparse error."""
import argparse

import numpy as np
import pytest
from parafoil_bringup.core.campaign import load_campaign, scenario
from parafoil_bringup.core.closed_loop import known_wind, truth_wind
from parafoil_common.core import WindProfile


@pytest.fixture
def gust_preview(load_script):
    return load_script("benchmarks/gust_preview.py")


def test_known_above_is_the_preview_above_and_the_mean_below(gust_preview):
    scn = scenario(load_campaign(None), 0, "scp")
    z = np.linspace(0.0, 600.0, 61)
    mean = known_wind(scn, truth_wind(scn))(z)
    gust = np.column_stack([np.sin(z / 37.0), np.cos(z / 23.0)])      # any gust recording
    preview = WindProfile(z, mean[:, 0] + gust[:, 0], mean[:, 1] + gust[:, 1])
    w = gust_preview.known_above(preview, scn, 200.0)
    got = w(z)
    above = z >= 200.0
    assert np.allclose(got[above], mean[above] + gust[above])
    assert np.allclose(got[~above], mean[~above])
    assert np.array_equal(w.altitude_m, preview.altitude_m)
    # above the whole recording: nothing known; at the ground: everything
    assert np.allclose(gust_preview.known_above(preview, scn, 1e4)(z), mean)
    assert np.allclose(gust_preview.known_above(preview, scn, 0.0)(z), mean + gust)


@pytest.mark.parametrize("text", ["1,x", "-5", "80,nan"])
def test_bad_heights_are_an_argparse_error(gust_preview, text):
    with pytest.raises(argparse.ArgumentTypeError):
        gust_preview._heights(text)


def test_heights_parse(gust_preview):
    assert gust_preview._heights("0, 40,120") == [0.0, 40.0, 120.0]
