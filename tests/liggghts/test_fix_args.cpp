// The argument parser of fix ibd/superquadric, without LIGGGHTS.
#include <gtest/gtest.h>

#include <sstream>

#include "liggghts/fix_args.hpp"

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
}  // namespace

TEST(FixArgs, DefaultsAndRequired) {
    FixConfig c;
    ASSERT_EQ(parse("grid 6 shape 1 1 2 3 4 initial_temperature 300", c), "");
    EXPECT_EQ(c.grid, 6);
    EXPECT_EQ(c.every, 1);
    EXPECT_EQ(c.scheme, "euler");
    EXPECT_EQ(c.precision, ibd::Precision::Double);
    EXPECT_EQ(c.shape_units, ibd::lig::ShapeUnits::Absolute);
    EXPECT_EQ(c.density, ibd::lig::DensitySource::Mass);
    EXPECT_FALSE(c.orientation_random);
    EXPECT_DOUBLE_EQ(c.t0, 300);
    EXPECT_TRUE(c.rules.empty());
    EXPECT_DOUBLE_EQ(c.shapes.at(1).c, 3);
    EXPECT_DOUBLE_EQ(c.shapes.at(1).m, 4);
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
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 surface_flux +q 3", "'+q' is neither a patch"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 wobble 3", "unknown keyword 'wobble'"},
        {"grid 6 shape 1 1 1 1 2", "keyword 'initial_temperature' is required"},
        {"grid 6 shape 1 1 1 1 2 initial_temperature 1 vtk_prefix out/x",
         "'vtk_every' and 'vtk_prefix' must be given together"},
    };
    for (const auto& [text, expect] : cases) {
        FixConfig c;
        const std::string err = parse(text, c);
        EXPECT_NE(err.find(expect), std::string::npos) << text << " -> " << err;
    }
}
