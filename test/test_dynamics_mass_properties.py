# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Validation of the mass properties and their parameters in the shipped configs."""

import numpy as np
import pytest

from stewart_ros.core.hexapod.mass_properties import (MASS_PARAMETERS,
                                                      mass_properties_from_parameters,
                                                      MassPropertiesError)
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import check_types, load_params_file
from stewart_ros.core.validation import GeometryError
from support.mechanisms import CONFIG_DIR

# The hexapod configs that carry a mass block.
SHIPPED = [CONFIG_DIR / 'hexapod.yaml', CONFIG_DIR / 'geng1992_example.yaml']


@pytest.fixture
def geometry():
    """Return the shipped laboratory hexapod (legs 0.50 m to 0.70 m)."""
    return geometry_from_file(CONFIG_DIR / 'hexapod.yaml')


@pytest.mark.parametrize('path', SHIPPED, ids=[p.name for p in SHIPPED])
def test_shipped_configs_have_valid_mass_properties(path):
    """Every shipped config states its mass block with the right types, and it validates."""
    params = load_params_file(path)
    assert check_types(params, MASS_PARAMETERS) == []
    missing = [s.name for s in MASS_PARAMETERS if s.name not in params]
    assert missing == []
    mp = mass_properties_from_parameters(params, geometry_from_file(path))
    assert mp.platform_mass > 0.0
    assert not mp.platform_inertia.flags.writeable


def test_defaults_are_valid_for_the_laboratory_hexapod(geometry):
    """The ParamSpec defaults describe a plausible mechanism."""
    mp = mass_properties_from_parameters({}, geometry)
    assert mp.platform_mass == 10.0
    np.testing.assert_allclose(mp.gravity, [0.0, 0.0, -9.80665])
    assert not mp.legs_massless
    assert mp.with_massless_legs().legs_massless


@pytest.mark.parametrize('name, value, fragment', [
    ('platform_mass', -1.0, 'negative'),
    ('leg_rod_mass', [0.8] * 5 + [-0.1], 'leg_6'),
    ('leg_cylinder_mass', [-1.0] + [1.5] * 5, 'leg_1'),
    ('platform_inertia', [0.1, 0.02, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1], 'not symmetric'),
    ('platform_inertia', [0.1, 0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 0.1], 'positive definite'),
    ('platform_inertia', [0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.5], 'triangle'),
    ('platform_inertia', [0.1] * 8, 'expected 9'),
    ('leg_rod_length', [0.55] + [0.35] * 5, 'longer than the minimum leg length'),
    ('leg_rod_length', [0.0] * 6, 'not > 0'),
    ('leg_cylinder_length', [0.45] * 5 + [0.6], 'past the platform joint'),
    ('leg_rod_length', [0.20] * 6, 'leave the cylinder'),
    ('leg_force_limit', [0.0] * 6, 'not > 0'),
    ('gravity', [0.0, float('nan'), -9.8], 'not finite'),
    ('tool_point', [0.0, 0.0], 'expected 3'),
])
def test_invalid_mass_properties_name_parameter_and_reason(geometry, name, value, fragment):
    """Each invalid value is rejected with the parameter, the value and the reason."""
    with pytest.raises(MassPropertiesError) as info:
        mass_properties_from_parameters({name: value}, geometry)
    assert info.value.parameter == name
    assert fragment in str(info.value)
    assert isinstance(info.value, GeometryError)


def test_massless_legs_skip_the_telescope_check(geometry):
    """A leg without mass may have any cylinder and rod lengths within the stroke."""
    params = {'leg_cylinder_length': [0.30] * 6, 'leg_cylinder_mass': [0.0] * 6,
              'leg_rod_mass': [0.0] * 6}
    assert mass_properties_from_parameters(params, geometry).legs_massless


def test_zero_mass_platform_needs_zero_inertia(geometry):
    """Inertia without mass is not a rigid body."""
    with pytest.raises(MassPropertiesError, match='zero mass'):
        mass_properties_from_parameters({'platform_mass': 0.0}, geometry)
    mp = mass_properties_from_parameters({'platform_mass': 0.0, 'platform_inertia': [0.0] * 9},
                                         geometry)
    assert mp.platform_mass == 0.0


def test_specs_are_documented_with_units():
    """Every mass parameter says its unit and has a default of the declared size."""
    for spec in MASS_PARAMETERS:
        assert any(u in spec.description for u in ('kg', ' m', 'N', 'm/s^2')), spec.name
        if spec.size is not None:
            assert len(spec.default) == spec.size
            assert all(isinstance(v, float) for v in spec.default)
