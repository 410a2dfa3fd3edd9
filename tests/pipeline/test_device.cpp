// Device files: the two validation devices read back with the values their
// tables give, the built-in default equals le-single-stage.yaml, and every kind
// of bad input gives an InputError naming the field and file:line:column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "device_text.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/units.hpp"

namespace mp = microcomp::pipeline;

namespace {

const std::filesystem::path kDevices =
    std::filesystem::path(MICROCOMP_SOURCE_DIR) / "validation/devices";

using microcomp::test::mutate;
using microcomp::test::single_stage_text;

std::string location_of(const std::string& text, const std::string& needle) {
  return microcomp::test::location_of(text, needle, "dev.yaml");
}

microcomp::InputError parse_error(const std::string& text) {
  try {
    mp::parse_device(text, "dev.yaml");
  } catch (const microcomp::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return microcomp::InputError("", "");
}

}  // namespace

TEST(DeviceFilesRead, SingleStageValuesTracedToTables) {
  const mp::Device d = mp::load_device(kDevices / "le-single-stage.yaml");
  EXPECT_EQ(d.name, "le-single-stage");
  ASSERT_EQ(d.diaphragm.layers.size(), 2u);
  // Table 3-2: Ro = 10 mm, Ri = 7.5 mm, Td = Tp = 0.21 mm, E 110 / 63 GPa.
  EXPECT_DOUBLE_EQ(d.diaphragm.plate_radius(), 10e-3);
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[1].radius, 7.5e-3);
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[0].thickness, 0.21e-3);
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[0].material.youngs_modulus, 110e9);
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[1].material.youngs_modulus, 63e9);
  EXPECT_TRUE(d.diaphragm.layers[1].piezo);
  // Table 5-1 volumes; Section 6.2 drive.
  ASSERT_EQ(d.stages.size(), 1u);
  EXPECT_DOUBLE_EQ(*d.stages[0].stroke_volume, 4.8e-9);
  EXPECT_DOUBLE_EQ(d.stages[0].dead_volume, 7.86e-9);
  EXPECT_DOUBLE_EQ(d.stages[0].drive.frequency, 5800.0);
  EXPECT_DOUBLE_EQ(d.stages[0].drive.voltage_amplitude, 30.0);
  // Table 3-6 / 3-10 / Appendix B valve.
  const mp::Valve* v = d.find_valve("su8-tether");
  ASSERT_NE(v, nullptr);
  EXPECT_DOUBLE_EQ(v->seat_hole_radius, 0.5e-3);
  EXPECT_DOUBLE_EQ(v->plate_radius, 0.8e-3);
  EXPECT_DOUBLE_EQ(*v->lumped.stiffness, 473.0);
  EXPECT_DOUBLE_EQ(*v->lumped.effective_mass, 7.49e-7);
  // sccm/kPa to kg/(s Pa) on 5.3e-11: unit-conversion round-off
  EXPECT_NEAR(*v->lumped.reverse_leak_coefficient, 2.45 * mp::kSccmInKgPerSecond / 1e3, 1e-22);
  EXPECT_DOUBLE_EQ(d.gas.polytropic_index, 1.401);
  EXPECT_DOUBLE_EQ(d.gas.ambient_pressure, 101325.0);
  EXPECT_DOUBLE_EQ(*d.measured.max_pressure_rise, 9500.0);
}

TEST(DeviceFilesRead, TwoStageIsConfigurationAWithSecondStageFedByFirst) {
  const mp::Device d = mp::load_device(kDevices / "le-two-stage.yaml");
  ASSERT_EQ(d.stages.size(), 2u);
  ASSERT_EQ(d.interconnects.size(), 1u);
  EXPECT_EQ(d.interconnects[0].config, mp::InterconnectConfig::A);
  EXPECT_TRUE(d.stages[1].inlet_valve.empty());
  EXPECT_DOUBLE_EQ(d.stages[0].drive.frequency, 4800.0);
  EXPECT_DOUBLE_EQ(d.stages[1].drive.frequency, 5260.0);
}

TEST(DeviceFilesRead, BuiltInDefaultEqualsSingleStageFile) {
  const mp::Device builtin = mp::default_device();
  const mp::Device file = mp::load_device(kDevices / "le-single-stage.yaml");
  EXPECT_EQ(builtin.name, file.name);
  // Same text compiled in: every recorded value location is the same line:col.
  ASSERT_EQ(builtin.locations.size(), file.locations.size());
  for (const auto& [field, where] : file.locations) {
    const std::string builtin_where = builtin.location_of(field);
    EXPECT_EQ(builtin_where.substr(builtin_where.find(".yaml>") + 6),
              where.substr(where.find(".yaml") + 5))
        << field;
  }
  EXPECT_DOUBLE_EQ(*builtin.stages[0].stroke_volume, *file.stages[0].stroke_volume);
}

TEST(DeviceFilesRead, DeadVolumeFromGeometry) {
  const std::string text = mutate(single_stage_text(), "dead_volume: 7.86e-9 m^3",
                                  "dead_volume_parts:\n      - {radius: 0.25 mm, length: 2 mm}\n"
                                  "      - {radius: 1 mm, length: 1 mm}");
  const mp::Device d = mp::parse_device(text, "dev.yaml");
  const double expected = std::numbers::pi * (0.25e-3 * 0.25e-3 * 2e-3 + 1e-3 * 1e-3 * 1e-3);
  EXPECT_NEAR(d.stages[0].dead_volume, expected, 1e-12 * expected);  // sum of two products
}

TEST(DeviceFilesRead, InlineMaterialAndOverride) {
  const std::string text = mutate(single_stage_text(), "material: brass",
                                  "material: {base: brass, density: 8470 kg/m^3}");
  const mp::Device d = mp::parse_device(text, "dev.yaml");
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[0].material.density, 8470.0);
  EXPECT_DOUBLE_EQ(d.diaphragm.layers[0].material.youngs_modulus, 110e9);
}

TEST(DeviceFilesRead, ValveFlowAndStrokeModels) {
  std::string text = mutate(single_stage_text(), "      flow_coefficient: 0.7 ",
                            "      flow_model: lubrication\n      loss_factor_viscous: 1.04\n"
                            "      loss_factor_inertial: 0.74\n      flow_coefficient: 0.7 ");
  text = mutate(text, "    dead_volume: 7.86e-9 m^3",
                "    stroke_model: diaphragm\n    dead_volume: 7.86e-9 m^3");
  const mp::Device d = mp::parse_device(text, "dev.yaml");
  EXPECT_EQ(d.valves[0].lumped.flow_model, mp::ValveFlowModel::lubrication);
  EXPECT_DOUBLE_EQ(*d.valves[0].lumped.loss_factor_viscous, 1.04);
  EXPECT_DOUBLE_EQ(*d.valves[0].lumped.loss_factor_inertial, 0.74);
  EXPECT_EQ(d.stages[0].stroke_model, mp::StrokeModel::diaphragm);
  EXPECT_EQ(parse_error(mutate(text, "flow_model: lubrication", "flow_model: magic")).field(),
            "valves[0].lumped.flow_model");
  EXPECT_EQ(parse_error(mutate(text, "stroke_model: diaphragm", "stroke_model: piston")).field(),
            "stages[0].stroke_model");
}

// The valve's structural model: the built-in device's reference solid, the production
// mesh of the solid when the file names none, and every other model by its name.
TEST(DeviceFilesRead, ValveStructureModels) {
  using microcomp::fem::ValveStructureModel;
  const std::string text = single_stage_text();
  EXPECT_EQ(mp::parse_device(text, "dev.yaml").valves[0].structure_model,
            ValveStructureModel::solid);
  const std::size_t at = text.find("    model: solid ");
  ASSERT_NE(at, std::string::npos);
  const std::string without = text.substr(0, at) + text.substr(text.find('\n', at) + 1);
  EXPECT_EQ(mp::parse_device(without, "dev.yaml").valves[0].structure_model,
            ValveStructureModel::coarse_solid);
  for (const auto model : {ValveStructureModel::coarse_solid, ValveStructureModel::plate,
                           ValveStructureModel::kirchhoff_plate}) {
    const std::string named =
        mutate(text, "    model: solid ",
               "    model: " + std::string(microcomp::fem::to_string(model)) + " ");
    EXPECT_EQ(mp::parse_device(named, "dev.yaml").valves[0].structure_model, model);
  }
  const microcomp::InputError e =
      parse_error(mutate(text, "    model: solid ", "    model: shell "));
  EXPECT_EQ(e.field(), "valves[0].model");
  EXPECT_NE(std::string(e.what()).find("'coarse_solid'"), std::string::npos) << e.what();
}

// --- bad input: each names the field and file:line:column ---------------------

TEST(DeviceFilesRejectBadInput, UnknownKey) {
  const std::string text =
      mutate(single_stage_text(), "      thickness: 0.21 mm   # Table 3-2, T_d",
             "      thikness: 0.21 mm");
  const auto e = parse_error(text);
  EXPECT_EQ(e.field(), "diaphragm.layers[0].thikness");
  EXPECT_EQ(e.location(), location_of(text, "thikness"));
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

// Independent problems in different blocks are reported together, each with
// its own field and location; a misspelt key is one problem (with the key it
// resembles), not also a missing one; a stage naming a valve whose own block
// failed is not a second problem.
TEST(DeviceFilesRejectBadInput, AllProblemsOfAFileAtOnce) {
  std::string text = single_stage_text();
  text = mutate(text, "      thickness: 0.21 mm   # Table 3-2, T_d", "      thikness: 0.21 mm");
  text = mutate(text, "plate_thickness: 100 um", "plate_thickness: -100 um");
  text = mutate(text, "  viscosity: 1.983e-5 Pa s", "");
  text = mutate(text, "stages:", "colour: blue\nstages:");
  try {
    mp::parse_device(text, "dev.yaml");
    FAIL() << "expected InputErrors";
  } catch (const microcomp::InputErrors& e) {
    std::vector<std::string> fields;
    for (const auto& p : e.problems()) fields.push_back(p.field());
    const std::vector<std::string> expected = {"colour", "diaphragm.layers[0].thikness",
                                               "valves[0].plate_thickness", "gas.viscosity"};
    EXPECT_EQ(fields, expected);
    EXPECT_EQ(e.problems()[0].location(), location_of(text, "colour"));
    EXPECT_EQ(e.problems()[1].location(), location_of(text, "thikness"));
    EXPECT_NE(e.problems()[1].message().find("did you mean 'thickness'?"), std::string::npos);
    EXPECT_EQ(e.problems()[2].location(), location_of(text, "-100 um"));
    EXPECT_EQ(e.problems()[3].location(), location_of(text, "name: air"));
    // what() is the problems one per line, the first problem first.
    EXPECT_EQ(std::count(e.what(), e.what() + std::strlen(e.what()), '\n'), 3);
    EXPECT_EQ(e.field(), "colour");
  }
}

// A file of many bad keys reports the first twenty and counts the rest.
TEST(DeviceFilesRejectBadInput, ManyProblemsAreCappedWithACount) {
  std::string text = "schema: 1\nname: x\n";
  for (int i = 0; i < 30; ++i) text += "bad" + std::to_string(i) + ": 1\n";
  try {
    mp::parse_device(text, "dev.yaml");
    FAIL() << "expected InputErrors";
  } catch (const microcomp::InputErrors& e) {
    ASSERT_EQ(e.problems().size(), 21u);
    EXPECT_EQ(e.problems()[0].field(), "bad0");
    // 30 unknown keys + the missing diaphragm, valves, stages and gas blocks.
    EXPECT_EQ(e.problems()[20].message(), "and 14 more problems not shown");
  }
}

TEST(DeviceFilesRejectBadInput, MissingRequiredKey) {
  const std::string text = mutate(single_stage_text(), "  viscosity: 1.983e-5 Pa s", "");
  const auto e = parse_error(text);
  EXPECT_EQ(e.field(), "gas.viscosity");
  EXPECT_EQ(e.location(), location_of(text, "name: air"));  // the gas mapping starts there
  EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos);
}

TEST(DeviceFilesRejectBadInput, NegativeThickness) {
  const std::string text = mutate(single_stage_text(), "thickness: 0.21 mm", "thickness: -0.2 mm");
  const auto e = parse_error(text);
  EXPECT_EQ(e.field(), "diaphragm.layers[0].thickness");
  EXPECT_EQ(e.location(), location_of(text, "-0.2 mm"));
  EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos);
}

TEST(DeviceFilesRejectBadInput, WrongDimension) {
  const std::string text = mutate(single_stage_text(), "thickness: 0.21 mm", "thickness: 0.2 kg");
  const auto e = parse_error(text);
  EXPECT_EQ(e.field(), "diaphragm.layers[0].thickness");
  EXPECT_EQ(e.location(), location_of(text, "0.2 kg"));
  EXPECT_NE(std::string(e.what()).find("length"), std::string::npos);
}

TEST(DeviceFilesRejectBadInput, PiezoLargerThanPlate) {
  const std::string text = mutate(single_stage_text(), "radius: 7.5 mm", "radius: 12 mm");
  const auto e = parse_error(text);
  EXPECT_EQ(e.field(), "diaphragm.layers[1].radius");
  EXPECT_EQ(e.location(), location_of(text, "12 mm"));
  EXPECT_NE(std::string(e.what()).find("larger than the plate radius"), std::string::npos);
}

TEST(DeviceFilesRejectBadInput, YamlSyntaxError) {
  const std::string text = mutate(single_stage_text(), "  edge: clamped", "  edge: [clamped");
  const auto e = parse_error(text);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(e.location().rfind("dev.yaml:", 0), 0u) << e.location();
  EXPECT_GT(std::count(e.location().begin(), e.location().end(), ':'), 1);
}

TEST(DeviceFilesRejectBadInput, MissingFile) {
  try {
    mp::load_device("/nonexistent/device.yaml");
    FAIL();
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.location(), "/nonexistent/device.yaml");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

TEST(DeviceFilesRejectBadInput, ValueRangesAndReferences) {
  const std::string base = single_stage_text();
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases = {
      {"restitution: 0.2", "restitution: 1.5", "valves[0].lumped.restitution"},
      {"damping_ratio: 0.095", "damping_ratio: -0.1", "valves[0].lumped.damping_ratio"},
      {"frequency: 5.8 kHz", "frequency: 0 Hz", "stages[0].drive.frequency"},
      {"dead_volume: 7.86e-9 m^3", "dead_volume: -1e-9 m^3", "stages[0].dead_volume"},
      {"outlet_valve: su8-tether", "outlet_valve: nope", "stages[0].outlet_valve"},
      {"material: PZT-5A", "material: brass", "diaphragm.layers[1].material"},
      {"material: brass", "material: unobtainium", "diaphragm.layers[0].material"},
      {"polytropic_index: 1.401", "polytropic_index: 0.5", "gas.polytropic_index"},
      {"phase: 0 deg", "phase: 10 Hz", "stages[0].drive.phase"},
      {"schema: 1", "schema: 2", "schema"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const auto e = parse_error(mutate(base, c.from, c.to));
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_EQ(e.location().rfind("dev.yaml:", 0), 0u) << e.what();
  }
}

// The tether planform: arms as read (turns in degrees, first arm at 90 deg), and
// bad geometry reported with the arm and segment named and a file location.
TEST(DeviceFilesRead, TetherPlanform) {
  const mp::Device d = mp::parse_device(single_stage_text(), "dev.yaml");
  const mp::Valve& v = d.valves.front();
  ASSERT_TRUE(v.tether.has_value());
  ASSERT_EQ(v.tether->arms.size(), 3u);
  EXPECT_DOUBLE_EQ(v.tether->plate_radius, v.plate_radius);
  EXPECT_DOUBLE_EQ(v.tether->seat_hole_radius, v.seat_hole_radius);
  // degrees read (and any deg/rad round trip): round-off
  EXPECT_NEAR(v.tether->arms[1].root_angle_degrees - v.tether->arms[0].root_angle_degrees, 120.0,
              1e-9);
  ASSERT_EQ(v.tether->arms[0].segments.size(), 3u);
  EXPECT_NEAR(v.tether->arms[0].segments[1].turn_degrees, 90.0, 1e-9);
  EXPECT_NEAR(v.tether->arms[0].segments[2].turn_degrees, -90.0, 1e-9);
}

TEST(DeviceFilesRejectBadInput, TetherGeometry) {
  const std::string base = single_stage_text();
  struct Case {
    std::string from, to, field_part;
  };
  const std::vector<Case> cases = {
      {"{length: 1.2 mm, width: 0.163 mm, turn: 90 deg}",
       "{length: 1.2 mm, width: 0 mm, turn: 90 deg}", "segments[1].width"},
      {"{length: 1.2 mm, width: 0.163 mm, turn: 90 deg}",
       "{length: 1.2 mm, width: 0.1 kg, turn: 90 deg}", "segments[1].width"},
      // Arms 4 mm long turning back across the plate and each other.
      {"{length: 1.2 mm, width: 0.163 mm, turn: 90 deg}",
       "{length: 4 mm, width: 0.1 mm, turn: 170 deg}", "valves[0].tether"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const auto e = parse_error(mutate(base, c.from, c.to));
    EXPECT_NE(e.field().find(c.field_part), std::string::npos) << e.what();
    EXPECT_EQ(e.location().rfind("dev.yaml:", 0), 0u) << e.what();
  }
}

// An outline valve (CAD form) reads into the same planform the FE meshes.
TEST(DeviceFilesRead, OutlinePlanform) {
  const microcomp::test::OutlineDevice o = microcomp::test::outline_device(0.127, 2.0);
  const mp::Device d = mp::parse_device(o.text, "dev.yaml");
  const mp::Valve& v = d.valves.front();
  ASSERT_TRUE(v.outline.has_value());
  EXPECT_FALSE(v.tether.has_value());
  EXPECT_EQ(v.outline->anchored_edges, o.anchored_edges);
  EXPECT_DOUBLE_EQ(v.outline->plate_radius, 0.8e-3);
  EXPECT_NEAR(std::hypot(v.outline->outline.outer.front().x, v.outline->outline.outer.front().y),
              0.8e-3, 1e-8);  // "unit: 1 mm"; std::to_string wrote 6 decimals of mm
}

TEST(DeviceFilesRejectBadInput, OutlinePlanform) {
  const microcomp::test::OutlineDevice o = microcomp::test::outline_device(0.127, 2.0);
  // An anchored edge index past the last outer edge.
  const std::string bad = mutate(o.text, "anchored_edges: [" + std::to_string(o.anchored_edges[0]),
                                 "anchored_edges: [999");
  const auto e = parse_error(bad);
  EXPECT_NE(e.field().find("planform.anchored_edges"), std::string::npos) << e.what();
  EXPECT_EQ(e.location().rfind("dev.yaml:", 0), 0u) << e.what();
  // Both forms at once.
  std::string both = single_stage_text();
  both.insert(both.find("    lumped:"),
              o.text.substr(o.text.find("    planform:"),
                            o.text.find("    lumped:") - o.text.find("    planform:")));
  EXPECT_EQ(parse_error(both).field(), "valves[0].planform");
}

// The name becomes the default results folder: a plain file name, located when not.
TEST(DeviceFilesRead, NameIsAPlainFileName) {
  for (const char* good : {"le-single-stage", "v2.1_test", "A"}) {
    const auto d = mp::parse_device(
        mutate(single_stage_text(), "name: le-single-stage", std::string("name: ") + good),
        "dev.yaml");
    EXPECT_EQ(d.name, good);
  }
  for (const std::string& bad : std::vector<std::string>{
           "../victim", "/abs/path", "\"\"", ".hidden", "a b", "a\\\\b", std::string(129, 'n')}) {
    const std::string text = mutate(single_stage_text(), "name: le-single-stage", "name: " + bad);
    const auto e = parse_error(text);
    EXPECT_EQ(e.field(), "name") << bad;
    EXPECT_EQ(e.location(), location_of(text, bad)) << bad;
  }
}

// Values are checked after their unit, against the plausible range of their
// dimension; keys must be plain names; text must be UTF-8; counts are bounded.
TEST(DeviceFilesRejectBadInput, ImplausibleValuesKeysTextAndCounts) {
  struct Case {
    std::string from, to, field, needle, says;
  };
  const std::vector<Case> cases = {
      {"seat_hole_radius: 0.5 mm", "seat_hole_radius: 1e-300 mm", "valves[0].seat_hole_radius",
       "1e-300 mm", "plausible range"},
      {"viscosity: 1.983e-5 Pa s", "viscosity: 1e-300 Pa s", "gas.viscosity", "1e-300 Pa s",
       "plausible range"},
      {"stiffness: 473 N/m", "stiffness: 1e-300 N/m", "valves[0].lumped.stiffness", "1e-300 N/m",
       "plausible range"},
      {"viscosity: 1.983e-5 Pa s", "viscosity: 1e-305 uPa s", "gas.viscosity", "1e-305 uPa s",
       "underflows"},
      {"thickness: 0.21 mm", "thickness: 1e300 km", "diaphragm.layers[0].thickness", "1e300 km",
       "plausible range"},
      {"density: 1.225 kg/m^3", "density: inf kg/m^3", "gas.density", "inf kg/m^3", "not finite"},
      {"thickness: 0.21 mm", "thickness: 0.21 (m^65536)^65536 m", "diaphragm.layers[0].thickness",
       "0.21 (m^65536)", "power 65536"},
      {"      arms: 3", "      arms: 2147483647", "valves[0].tether.arms", "2147483647", "1..32"},
      {"name: le-single-stage", "name: bad\xff name", "name", "bad\xff", "UTF-8"},
  };
  for (const Case& c : cases) {
    const std::string text = mutate(single_stage_text(), c.from, c.to);
    const auto e = parse_error(text);
    EXPECT_EQ(e.field(), c.field) << c.to << ": " << e.what();
    EXPECT_EQ(e.location(), location_of(text, c.needle)) << c.to << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.to << ": " << e.what();
  }
  const auto key = parse_error(mutate(single_stage_text(), "  name: air", "  [name]: air"));
  EXPECT_EQ(key.field(), "gas") << key.what();
  EXPECT_NE(std::string(key.what()).find("plain name"), std::string::npos) << key.what();
}

// The tutorial's device (docs/tutorial.md) reads back as the tutorial describes it.
TEST(DeviceFilesRead, TutorialDeviceIsTheOneTheTutorialDescribes) {
  const mp::Device d = mp::load_device(kDevices / "tutorial-steel-unimorph.yaml");
  EXPECT_EQ(d.name, "tutorial-steel-unimorph");
  ASSERT_EQ(d.diaphragm.layers.size(), 2u);
  EXPECT_NEAR(d.diaphragm.plate_radius(), 6e-3, 1e-15);  // mm, um, kHz to SI: round-off
  EXPECT_TRUE(d.diaphragm.has_piezo_layer());
  ASSERT_EQ(d.valves.size(), 1u);
  ASSERT_TRUE(d.valves[0].tether.has_value());
  EXPECT_EQ(d.valves[0].tether->arms.size(), 4u);
  EXPECT_NEAR(d.valves[0].initial_gap, 8e-6, 1e-18);
  ASSERT_EQ(d.stages.size(), 1u);
  EXPECT_NEAR(d.stages[0].drive.frequency, 9e3, 1e-9);
}
