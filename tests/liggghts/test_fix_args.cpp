// The argument parser of fix ibd/superquadric, without LIGGGHTS.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "liggghts/fix_args.hpp"
#include "liggghts/wall_keys.hpp"

using ibd::lig::FixConfig;
using ibd::lig::parse_fix_args;

namespace {
std::vector<std::string> words(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}
std::string parse(const std::string& text, FixConfig& cfg, int ntypes = 2) {
    return parse_fix_args(words(text), ntypes, cfg);
}

// The argument list `text` is refused with an error that contains `expect`.
void expect_error(const std::string& text, const std::string& expect) {
    FixConfig c;
    const std::string err = parse(text, c);
    EXPECT_NE(err.find(expect), std::string::npos) << text << " -> " << err;
}
}  // namespace

TEST(FixArgs, DefaultsAndRequired) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 2 3 4 initial_temperature 300", c), "");
    EXPECT_EQ(c.grid, 6);
    EXPECT_EQ(c.every, 1);
    EXPECT_EQ(c.scheme, "auto");  // the default that does not trap (explicit Euler at fine grids)
    EXPECT_FALSE(c.area_correction);
    EXPECT_TRUE(c.wall_temperatures.empty());
    EXPECT_EQ(c.precision, ibd::Precision::Double);
    EXPECT_EQ(c.shape_units, ibd::lig::ShapeUnits::Absolute);
    EXPECT_EQ(c.density, ibd::lig::DensitySource::Mass);
    EXPECT_FALSE(c.orientation_random);
    EXPECT_DOUBLE_EQ(c.t0, 300);
    EXPECT_TRUE(c.rules.empty());
    EXPECT_DOUBLE_EQ(c.shapes.at(1).c, 3);
    EXPECT_DOUBLE_EQ(c.shapes.at(1).m, 4);
}

TEST(FixArgs, StopAboveIsOffUnlessGiven) {
    FixConfig off, on;
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300", off), "");
    EXPECT_FALSE(std::isfinite(off.stop_above));
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 stop_above 1500", on), "");
    EXPECT_EQ(on.stop_above, 1500.0);
}

TEST(FixArgs, ContactReuse) {
    FixConfig c;
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 1", c), "");
    EXPECT_EQ(c.contact_reuse, 0.05);
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 1 contact_reuse 0", c), "");
    EXPECT_EQ(c.contact_reuse, 0.0);
}

TEST(FixArgs, SchemeDefaultFollowsTheBackend) {
    FixConfig cpu, pool, given;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300", cpu), "");
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 backend opencl", pool), "");
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 scheme rkl2", given), "");
    EXPECT_EQ(cpu.scheme, "auto");
    EXPECT_EQ(pool.scheme, "euler");  // the engine's default (it also runs rkl2, euler-fct, auto)
    EXPECT_EQ(given.scheme, "rkl2");
    for (const char* scheme : {"rkl2", "euler-fct", "auto"}) {
        FixConfig on_engine;
        EXPECT_EQ(parse(std::string("grid 6 shape 1 1 1 1 2 initial_temperature 300 backend opencl scheme ") + scheme,
                        on_engine), "");
        EXPECT_EQ(on_engine.scheme, scheme);
    }
}

TEST(FixArgs, WallTemperatureAndAreaCorrection) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 contact_model liggghts area_correction yes "
                    "wall_temperature floor 400 wall_temperature side adiabatic",
                    c),
              "");
    EXPECT_TRUE(c.area_correction);
    ASSERT_EQ(c.wall_temperatures.size(), 2u);
    EXPECT_EQ(c.wall_temperatures[0].first, "floor");
    EXPECT_DOUBLE_EQ(c.wall_temperatures[0].second, 400);
    EXPECT_EQ(c.wall_temperatures[1].second, ibd::lig::kAdiabaticWall);
    FixConfig none;  // adiabatic walls need no contact model
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 wall_temperature side adiabatic", none), "");
    for (const auto& [text, why] : std::vector<std::pair<std::string, std::string>>{
             {"contact_model liggghts wall_temperature floor 0", "temperature 0 must be > 0 K"},
             {"contact_model liggghts wall_temperature floor -5", "temperature -5 must be > 0 K"},
             {"contact_model liggghts wall_temperature floor nan", "neither a temperature"},
             {"contact_model liggghts wall_temperature floor 400 wall_temperature floor 300", "given twice"},
             {"contact_model liggghts area_correction maybe", "area_correction"},
             {"area_correction yes", "needs a contact_model other than none"},
             {"wall_temperature floor 400", "needs a contact_model other than none"}}) {
        FixConfig bad;
        const std::string err = parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 " + text, bad);
        EXPECT_NE(err.find(why), std::string::npos) << text << " -> " << err;
    }
}

// Wall contact keys (wall_keys.hpp): round trip, primitive walls keep -(w + 1), order is total.
TEST(WallKeys, RoundTripAndPrimitiveCompatibility) {
    using ibd::lig::WallKey;
    for (const WallKey w : {WallKey{0, 0, -1}, WallKey{3, 0, -1}, WallKey{63, 63, 0}, WallKey{5, 2, 2147483647L},
                            WallKey{1, 7, 12345}}) {
        const long key = ibd::lig::wall_key(w);
        EXPECT_LT(key, 0);
        EXPECT_LT(-static_cast<double>(key), 9007199254740992.0);  // exact as a double (2^53)
        const WallKey back = ibd::lig::decode_wall_key(key);
        EXPECT_EQ(back.wall, w.wall);
        EXPECT_EQ(back.mesh, w.mesh);
        EXPECT_EQ(back.triangle, w.triangle);
        EXPECT_EQ(static_cast<long>(static_cast<double>(key)), key);
    }
    EXPECT_EQ(ibd::lig::wall_key({4, 0, -1}), -5);
    EXPECT_NE(ibd::lig::wall_key({0, 1, 7}), ibd::lig::wall_key({1, 0, 7}));
}

TEST(FixArgs, SeveralShapesAndRulesInOrder) {
    FixConfig c;
    ASSERT_EQ(parse("grid 8 shape 1 1 1 1 2 2 1 0.5 0.5 6 initial_temperature v_T every 5 "
                    "shape_units radius orientation fixed 2 0 0 0 surface_temperature +x 350 "
                    "surface_flux -x 1e3 convection 20 290 precision float density atom",
                    c),
              "");
    ASSERT_EQ(c.shapes.size(), 2u);
    EXPECT_DOUBLE_EQ(c.shapes.at(2).m, 6);
    EXPECT_EQ(c.t0_variable, "T");
    EXPECT_EQ(c.every, 5);
    EXPECT_DOUBLE_EQ(c.q_fixed[0], 1.0);  // normalised
    ASSERT_EQ(c.rules.size(), 3u);
    EXPECT_EQ(c.rules[0].first, ibd::PatchSelector::PlusX);
    EXPECT_EQ(c.rules[0].second.type, IBD_BC_DIRICHLET);
    EXPECT_EQ(c.rules[1].second.type, IBD_BC_NEUMANN);
    EXPECT_EQ(c.rules[2].first, ibd::PatchSelector::Rest);  // convection takes what is left
    EXPECT_DOUBLE_EQ(c.rules[2].second.h, 20);
    EXPECT_EQ(c.precision, ibd::Precision::Float);
    ibd::Shape s;
    ASSERT_TRUE(ibd::lig::atom_shape(c, 2, 0.002, s));
    EXPECT_DOUBLE_EQ(s.a, 0.002);
    EXPECT_DOUBLE_EQ(s.b, 0.001);
    EXPECT_FALSE(ibd::lig::atom_shape(c, 3, 0.002, s));
}

TEST(FixArgs, RegionRules) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 surface_temperature hot_zone 400 "
                    "surface_flux -z 5 convection 10 300",
                    c),
              "");
    ASSERT_EQ(c.rule_regions.size(), 3u);
    EXPECT_EQ(c.rule_regions[0], "hot_zone");  // resolved by the fix (domain->find_region)
    EXPECT_EQ(c.rules[0].first, ibd::PatchSelector::All);
    EXPECT_EQ(c.rule_regions[1], "");
    EXPECT_EQ(c.rules[1].first, ibd::PatchSelector::MinusZ);
}

TEST(FixArgs, ConvectionPerAtom) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 surface_temperature +z 400 "
                    "convection property/atom hcoef tfluid",
                    c),
              "");
    EXPECT_EQ(c.convection_rule, 1);
    EXPECT_EQ(c.h_property, "hcoef");
    EXPECT_EQ(c.tinf_property, "tfluid");
}

TEST(FixArgs, ErrorsNameTheKeywordAndValue) {
    const std::pair<const char*, const char*> cases[] = {
        {"grid shape 1 1 1 1 2 initial_temperature 1", "keyword 'grid' is missing its value"},
        {"grid 2 shape 1 1 1 1 2 initial_temperature 1", "'2' is not an integer >= 4"},
        {"grid 6 shape 1 1 1 1 1.9 initial_temperature 1", "m = 1.9 must be >= 2"},
        {"grid 6 shape 1 -1 1 1 2 initial_temperature 1", "semi-axis a = -1 must be > 0"},
        {"grid 6 shape 5 1 1 1 2 initial_temperature 1", "atom type 5 > ntypes 2"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 every 0", "keyword 'every'"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 scheme nope", "'nope' is not"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 scheme trbdf2 backend opencl",
         "'trbdf2' is an implicit scheme and runs on the CPU only"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 surface_flux +q 3", "'+q' is neither a patch"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 wobble 3", "unknown keyword 'wobble'"},
        {"grid 6 shape 1 1 1 1 2", "keyword 'initial_temperature' is required"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 contact_reuse -0.1",
         "keyword 'contact_reuse': '-0.1' must be in [0, 1]"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 contact_reuse", "keyword 'contact_reuse' is missing its value"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 vtk_prefix out/x",
         "'vtk_every' and 'vtk_prefix' must be given together"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 stop_above", "keyword 'stop_above' is missing its value"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 stop_above 0",
         "keyword 'stop_above': '0' is not an absolute temperature"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 stop_above -5",
         "keyword 'stop_above': '-5' is not an absolute temperature"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 stop_above hot", "'hot'"},
    };
    for (const auto& [text, expect] : cases) expect_error(text, expect);
}

TEST(FixArgs, ShapeWithTwoExponents) {
    // shape TYPE a b c n1 [n2]: n2 (x-y exponent, LIGGGHTS blockiness[1]) only where the number
    // does not start the next group; one exponent keeps n1 = n2 = m.
    FixConfig one, two, mixed, tail;
    ASSERT_EQ(parse("grid 6 shape 1 1 2 3 4 6 initial_temperature 300", one), "");
    EXPECT_DOUBLE_EQ(one.shapes.at(1).m, 4);
    EXPECT_DOUBLE_EQ(one.shapes.at(1).n2, 6);
    ASSERT_EQ(parse("grid 6 shape 1 1e-3 1e-3 2e-3 4 6 2 1e-3 1e-3 1e-3 3 initial_temperature 300", two), "");
    EXPECT_DOUBLE_EQ(two.shapes.at(1).n2, 6);
    EXPECT_DOUBLE_EQ(two.shapes.at(2).m, 3);
    EXPECT_DOUBLE_EQ(two.shapes.at(2).n2, 0);
    ASSERT_EQ(parse("grid 6 shape 1 1e-3 1e-3 1e-3 2 2 1e-3 1e-3 1e-3 6 3 initial_temperature 300", mixed), "");
    EXPECT_DOUBLE_EQ(mixed.shapes.at(1).n2, 0);
    EXPECT_DOUBLE_EQ(mixed.shapes.at(2).m, 6);
    EXPECT_DOUBLE_EQ(mixed.shapes.at(2).n2, 3);
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 3 8 shape_units radius initial_temperature 300", tail), "");
    ibd::Shape s;
    ASSERT_TRUE(ibd::lig::atom_shape(tail, 1, 0.002, s));
    EXPECT_DOUBLE_EQ(s.n2, 8);  // scaling keeps both exponents
    EXPECT_DOUBLE_EQ(s.m, 3);
}

TEST(FixArgs, ShapeExponentErrorsNameTheKeywordAndValue) {
    const std::pair<const char*, const char*> cases[] = {
        {"grid 6 shape 1 1 1 1 4 1.5 initial_temperature 1", "keyword 'shape' (type 1): sharpness n2 = 1.5 must be >= 2"},
        {"grid 6 shape 1 1 1 1 4 0 initial_temperature 1", "keyword 'shape' (type 1): sharpness n2 = 0 must be >= 2"},
        {"grid 6 shape 1 1 1 1 1.5 4 initial_temperature 1", "keyword 'shape' (type 1): sharpness n1 = 1.5 must be >= 2"},
        {"grid 6 shape 1 1 1 1 4 2 2 1 1 2 2 initial_temperature 1", "keyword 'shape': '2' may be n2 or the next atom type"},
    };
    for (const auto& [text, expect] : cases) expect_error(text, expect);
}

// heat_generation TYPE constant QVOL | TYPE arrhenius Q A E | TYPE total v_name (docs/sources.md).
TEST(FixArgs, HeatGeneration) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 heat_generation 1 constant 2e6 "
                    "heat_generation * constant 1e5 heat_generation 2 arrhenius 1e6 1e10 8e4", c), "");
    EXPECT_DOUBLE_EQ(c.generation.at(1).q_vol, 2.1e6);
    EXPECT_FALSE(c.generation.at(1).arrhenius());
    EXPECT_DOUBLE_EQ(c.generation.at(2).q_vol, 1e5);
    EXPECT_DOUBLE_EQ(c.generation.at(2).arrhenius_Q, 1e6);
    EXPECT_DOUBLE_EQ(c.generation.at(2).arrhenius_A, 1e10);
    EXPECT_DOUBLE_EQ(c.generation.at(2).arrhenius_E, 8e4);
    FixConfig v;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 heat_generation 2 total v_w", v), "");
    EXPECT_EQ(v.generation_variables.size(), 1u);
    EXPECT_EQ(v.generation_variables.at(2), "w");
    const std::string base = "grid 6 shape 1 1 1 1 2 initial_temperature 300 ";
    const std::pair<const char*, const char*> bad[] = {
        {"heat_generation 0 constant 1", "'0' is not an atom type in 1..2 or *"},
        {"heat_generation 1 cubic 1", "'cubic' is not constant|arrhenius|total"},
        {"heat_generation 1 total w", "total 'w' is not v_name"},
        {"heat_generation 1 total", "keyword 'heat_generation' is missing its value (v_name"},
        {"heat_generation 1 constant inf", "'inf' is not a number"},
        {"heat_generation 1 arrhenius 1 1 -1", "arrhenius E = -1.000000 must be >= 0"},
        {"heat_generation 1 arrhenius 1 -2 1", "arrhenius A = -2.000000 must be >= 0"},
        {"heat_generation 1 arrhenius 1 1", "keyword 'heat_generation' is missing its value (E J/mol)"},
        {"heat_generation 1 arrhenius 1 1 1 heat_generation 1 arrhenius 1 1 1", "two arrhenius rates"},
    };
    for (const auto& [text, want] : bad) {
        FixConfig d;
        const std::string why = parse(base + text, d);
        EXPECT_NE(why.find(want), std::string::npos) << text << " -> " << why;
        EXPECT_NE(why.find("heat_generation"), std::string::npos) << why;
    }
}

// conductivity_tensor TYPE K11 K22 K33 K12 K13 K23 (docs/sources.md).
TEST(FixArgs, ConductivityTensor) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 conductivity_tensor 2 4 1 0.25 0.1 0 0.2", c), "");
    EXPECT_EQ(c.conductivity_tensors.count(1), 0u);
    EXPECT_DOUBLE_EQ(c.conductivity_tensors.at(2)[0][1], 0.1);
    EXPECT_DOUBLE_EQ(c.conductivity_tensors.at(2)[1][0], 0.1);
    EXPECT_DOUBLE_EQ(c.conductivity_tensors.at(2)[2][1], 0.2);
    FixConfig d;
    const std::string why = parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 conductivity_tensor * 1 1 1 2 0 0", d);
    EXPECT_NE(why.find("keyword 'conductivity_tensor' (type *): conductivity tensor is not positive definite"),
              std::string::npos) << why;
    FixConfig e;
    EXPECT_NE(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 conductivity_tensor 1 1 1 1", e)
                  .find("keyword 'conductivity_tensor' is missing its value (K12 W/(m K))"), std::string::npos);
}

// Each `prefix + words` is refused with a message containing its `expect`.
template <std::size_t N>
void expect_each_refused(const std::string& prefix, const std::pair<const char*, const char*> (&bad)[N]) {
    for (const auto& [words, expect] : bad) {
        FixConfig cfg;
        const std::string why = parse(prefix + words, cfg);
        EXPECT_NE(why.find(expect), std::string::npos) << words << " -> " << why;
    }
}

// k_table / cp_table TYPE N T1 v1 ... (docs/sources.md, "Temperature-dependent properties").
TEST(FixArgs, PropertyTables) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 k_table * 2 300 1.5 500 3 cp_table 2 1 300 900", c), "");
    ASSERT_EQ(c.property_tables.size(), 2u);
    EXPECT_DOUBLE_EQ(c.property_tables.at(1)->k.value(400), 2.25);
    EXPECT_TRUE(c.property_tables.at(1)->cp.empty());
    EXPECT_DOUBLE_EQ(c.property_tables.at(2)->cp.value(1000), 900);
    EXPECT_NE(c.property_tables.at(1), c.property_tables.at(2));  // one object per type
    const std::pair<const char*, const char*> bad[] = {
        {"k_table 3 1 300 1", "keyword 'k_table': '3' is not an atom type in 1..2 or *"},
        {"k_table 1 0 300 1", "keyword 'k_table': '0' is not an integer >= 1"},
        {"k_table 1 2 300 1 400", "keyword 'k_table' is missing its value (k W/(m K) at T2)"},
        {"k_table 1 1 abc 1", "keyword 'k_table': 'abc' is not a number (T1 K)"},
        {"k_table 1 2 300 1 300 2", "keyword 'k_table' (type 1): k table: entry 2: temperature 300 K does not increase"},
        {"k_table 1 1 300 0", "keyword 'k_table' (type 1): k table: entry 1: k = 0 at 300 K must be finite and > 0"},
        {"cp_table 1 1 300 nan", "keyword 'cp_table': 'nan' is not a number (c_p J/(kg K) at T1)"},
        {"cp_table 1 1 300 1e400", "keyword 'cp_table'"},
        {"k_table 1 1 300 1 scheme implicit", "keyword 'k_table': scheme 'implicit' does not run with"},
        {"cp_table 1 1 300 900 scheme euler-fct", "keyword 'cp_table': scheme 'euler-fct' does not run with"},
    };
    expect_each_refused("grid 6 shape 1 1 1 1 2 initial_temperature 300 ", bad);
}

// error_estimate every N [sample S] (docs/accuracy.md): off by default, 'every' read as its word.
TEST(FixArgs, ErrorEstimate) {
    FixConfig off;
    ASSERT_EQ(parse("grid 8 shape 1 1 2 3 4 initial_temperature 300", off), "");
    EXPECT_EQ(off.estimate_every, 0);
    FixConfig c;
    ASSERT_EQ(parse("grid 8 shape 1 1 2 3 4 error_estimate every 100 sample 8 initial_temperature 300 every 5", c), "");
    EXPECT_EQ(c.estimate_every, 100);
    EXPECT_EQ(c.estimate_sample, 8);
    EXPECT_EQ(c.every, 5);
    FixConfig d;
    ASSERT_EQ(parse("grid 16 shape 1 1 2 3 4 initial_temperature 300 error_estimate every 3", d), "");
    EXPECT_EQ(d.estimate_every, 3);
    EXPECT_EQ(d.estimate_sample, 8);  // the documented default
    const std::pair<const char*, const char*> bad[] = {
        {"error_estimate", "keyword 'error_estimate' is missing its value"},
        {"error_estimate every 0", "keyword 'error_estimate every': '0' is not an integer >= 1"},
        {"error_estimate every -3", "'-3' is not an integer >= 1"},
        {"error_estimate every 10 sample", "keyword 'error_estimate sample' is missing its value"},
        {"error_estimate every 10 sample 2000000", "'2000000' is larger than 1000000"},
        {"error_estimate sample 4", "'sample' is not 'every'"},
    };
    expect_each_refused("grid 8 shape 1 1 2 3 4 initial_temperature 300 ", bad);
    FixConfig large;
    EXPECT_NE(parse("grid 600 shape 1 1 2 3 4 initial_temperature 300 error_estimate every 1", large)
                  .find("keyword 'error_estimate' needs a grid of 4 to 512"), std::string::npos);
    for (const char* grid : {"grid 4", "grid 9", "grid 512"}) {
        FixConfig ok;
        EXPECT_EQ(parse(std::string(grid) + " shape 1 1 2 3 4 initial_temperature 300 error_estimate every 1", ok), "")
            << grid;
    }
}

// The keyword's word is parsed once into the enum the library gets; an unknown name is refused
// with the keyword, the value and the names of the table.
TEST(FixArgs, SchemeIsParsedOnceIntoTheEnum) {
    for (const ibd::SchemeEntry& e : ibd::scheme_table()) {
        FixConfig c;
        ASSERT_EQ(parse(std::string("grid 6 shape 1 1 1 1 2 initial_temperature 300 scheme ") + e.name, c), "");
        EXPECT_EQ(c.scheme, e.name);
        EXPECT_EQ(c.scheme_id, e.id) << e.name;
    }
    FixConfig cpu, pool, bad;
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300", cpu), "");
    ASSERT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 backend opencl", pool), "");
    EXPECT_EQ(cpu.scheme_id, ibd::Scheme::Auto);
    EXPECT_EQ(pool.scheme_id, ibd::Scheme::Euler);
    EXPECT_EQ(parse("grid 6 shape 1 1 1 1 2 initial_temperature 300 scheme bogus", bad),
              "keyword 'scheme': 'bogus' is not euler|euler-fct|rkl2|implicit|implicit-be|trbdf2|auto");
}
