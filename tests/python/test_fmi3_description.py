"""The FMI 3.0 modelDescription.xml of SmaBipennateActuator-fmi3.fmu,
written from the same modelDescription/variables.toml as the 2.0 one:
valid against fmpy's FMI 3.0 schema, no problem by fmpy's checks (variable
names, model structure), and the same variables as the 2.0 archive: names,
value references, units, descriptions (in the 3.0 function names:
`[[fmi3_word]]` in modelDescription/variables.toml), start values."""

import tomllib

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_model_description

import driver

WORDS = tomllib.loads((driver.ROOT / "modelDescription/variables.toml").read_text())["fmi3_word"]


def in_fmi3_words(text):
    """A 2.0 text as the 3.0 description words it."""
    for w in WORDS:
        text = text.replace(w["fmi2"], w["fmi3"])
    return text


@pytest.fixture(scope="module")
def fmi3():
    path = driver.FMU3
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `sma-actuator package --fmi-version 3`")
    return read_model_description(str(path), validate=True)  # the FMI 3.0 XSD


def test_the_description_has_no_problem_by_fmpys_checks(fmi3):
    assert fmi3.fmiVersion == "3.0"
    assert validate_model_description(fmi3, validate_variable_names=True,
                                      validate_model_structure=True) == []


def test_every_fmi2_variable_is_there_with_the_same_attributes(fmi3):
    fmi2 = read_model_description(str(driver.FMU))
    three = {v.name: v for v in fmi3.modelVariables}
    types = {"Real": "Float64", "Integer": "Int32"}
    for v in fmi2.modelVariables:
        w = three[v.name]
        assert (w.valueReference, w.causality, w.variability, w.initial) == \
            (v.valueReference, v.causality, v.variability, v.initial), v.name
        assert (w.type, w.unit, w.description, w.start) == \
            (types[v.type], v.unit, in_fmi3_words(v.description), v.start), v.name
        assert "fmi2" not in w.description, v.name


def test_both_interfaces_with_the_same_states_and_five_event_indicators(fmi3):
    fmi2 = read_model_description(str(driver.FMU))
    assert fmi3.modelExchange and fmi3.coSimulation
    assert fmi3.modelExchange.modelIdentifier == fmi2.coSimulation.modelIdentifier
    assert [d.variable.name for d in fmi3.derivatives] == [d.variable.name for d in fmi2.derivatives]
    assert len(fmi3.eventIndicators) == fmi2.numberOfEventIndicators == 5
    assert fmi3.instantiationToken != fmi2.guid
