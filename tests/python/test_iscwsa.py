"""The listing's uncertainty beside the industry's: ISCWSA's generic gyro-MWD error model
(OWSG GYRO-MWD, rev. 5) as `welleng` computes it for the same stations, and welleng's NEV → HLA
transform as an independent check of the listing's HLA covariances.

The ISCWSA model describes a stationary gyrocompassing tool surveyed station by station; FogMwd
surveys continuously with drilling-feature aiding, so its 1σ should be well inside ISCWSA's (docs/
discussion.md says which terms each carries). These tests run the standard well in the ideal hole
and in the field hole (docs/field.md).
"""

import json

import numpy as np
import pytest
import welleng as we

LATITUDE_DEG = 35.0
LONGITUDE_DEG = 116.0


@pytest.fixture(scope="module")
def listing(run_fogmwd, tmp_path_factory):
    """`fogmwd survey --method m4 --seed 1 --json` (the definitive, smoothed listing) and the
    real-time M3 listing of the same well."""
    out = {}
    for name, args in {"m4": ("--method", "m4"), "m3": ("--method", "m3", "--real-time"),
                       "m4-field": ("--method", "m4", "--scenario", "field"),
                       "m3-field": ("--method", "m3", "--real-time", "--scenario", "field")}.items():
        path = tmp_path_factory.mktemp("iscwsa") / f"{name}.json"
        run_fogmwd("survey", *args, "--seed", 1, "--json", path)
        out[name] = json.loads(path.read_text())
    return out


# The standard well's start (`fogmwd survey --help`: --start-inclination-deg, --start-azimuth-deg):
# the tie-in at MD 0, which the listing does not repeat.
START_INCLINATION_DEG = 20.0
START_AZIMUTH_DEG = 180.0


def stations_with_tie_in(doc):
    """MD, inclination and azimuth (deg) from the tie-in through every station of a listing."""
    st = [s["station"] for s in doc["stations"]]
    md = np.array([0.0] + [s["md_m"] for s in st])
    inc = np.array([START_INCLINATION_DEG] + [s["inclination_deg"] for s in st])
    azi = np.array([START_AZIMUTH_DEG] + [s["azimuth_deg"] for s in st])
    return md, inc, azi


def iscwsa(md, inc, azi):
    header = we.survey.SurveyHeader(latitude=LATITUDE_DEG, longitude=LONGITUDE_DEG,
                                    azi_reference="true")
    return we.survey.Survey(md=md, inc=inc, azi=azi, header=header, error_model="GYRO-MWD")


def sigma(cov):
    return np.sqrt(np.diag(np.asarray(cov)))


def test_the_reference_model_is_set_up_for_this_well(listing):
    """welleng's GYRO-MWD on the standard well's 140 m section at 35° N: the lateral term is the
    gyrocompassing azimuth error (∝ 1/(Ω cos L)) over the section, about 1.9 m at TD, north and
    vertical about 0.5 and 0.4 m. Guards against a wrong latitude, azimuth reference or unit."""
    md, inc, azi = stations_with_tie_in(listing["m4"])
    h, lat, a = sigma(iscwsa(md, inc, azi).cov_hla[-1])
    assert 1.5 < lat < 2.3, lat
    assert 0.3 < h < 0.7 and 0.25 < a < 0.55, (h, a)


@pytest.mark.parametrize("name", ["m4", "m3", "m4-field", "m3-field"])
def test_listing_1sigma_at_td_inside_the_industry_model(listing, name):
    """The aided continuous survey beats the stationary gyro model: lateral 1σ at TD at most
    half of GYRO-MWD's, high-side (and, but for the real-time field listing, along-hole) no larger
    than it; in the ideal hole and in the field hole (`--scenario field`, the filter's field
    states on), whose 1σ carries the depth, misalignment and g-sensitivity terms."""
    doc = listing[name]
    md, inc, azi = stations_with_tie_in(doc)
    reference = sigma(iscwsa(md, inc, azi).cov_hla[-1])
    ours = sigma(doc["stations"][-1]["station"]["covariance_hla_m2"])
    print(f"{name}: 1σ at TD (high side, lateral, along hole) FogMwd {ours.round(3)} m, "
          f"GYRO-MWD {reference.round(3)} m")
    assert ours[1] <= 0.5 * reference[1], (ours, reference)
    assert ours[0] <= reference[0], (ours, reference)
    if name == "m3-field":
        # The real-time M3 knows the along-hole position from the tally alone: nothing it
        # observes removes the depth reference error (0.35 m at the preset, OWSG DRFR), so its
        # 1σ may not claim less. It is not held below GYRO-MWD's: the inertial share the
        # g-sensitivity states leave before the smoother adds to the depth terms (0.475 against
        # the model's 0.382 m at seed 1; 0.373 m with the g-sensitivity set to 0;
        # docs/field-results.md).
        assert ours[2] >= 0.35, (ours, reference)
    else:
        assert ours[2] <= reference[2], (ours, reference)


def test_hla_covariance_is_the_nev_one_rotated_as_welleng_rotates_it(listing):
    """Every station's HLA covariance equals welleng's NEV → HLA transform of its NEV covariance
    (an independent implementation of the high-side / lateral / along-hole axes)."""
    st = [s["station"] for s in listing["m4"]["stations"]]
    survey = np.array([[s["md_m"], np.radians(s["inclination_deg"]), np.radians(s["azimuth_deg"])]
                       for s in st])
    nev = np.array([s["covariance_nev_m2"] for s in st])
    hla = np.array([s["covariance_hla_m2"] for s in st])
    theirs = we.utils.NEV_to_HLA(survey, nev)
    scale = np.abs(hla).max()
    np.testing.assert_allclose(hla, theirs, rtol=0, atol=1e-9 * scale)
