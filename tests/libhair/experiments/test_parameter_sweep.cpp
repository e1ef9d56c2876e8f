#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/experiments/parameter_sweep.h"

using namespace hair;

namespace {

// The InvalidInputException `f` throws, with its message checked for every needle.
template <typename F>
void expect_invalid(F f, const std::vector<std::string>& needles)
{
    try
    {
        f();
        ADD_FAILURE() << "no exception, expected InvalidInputException";
    }
    catch (const InvalidInputException& e)
    {
        for (const std::string& n : needles)
            EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
                << "'" << e.what() << "' does not mention '" << n << "'";
    }
}

StyleDocument three_wisps(const Head& head)
{
    StyleDocument doc;
    doc.units = head.units();
    const auto& scalp = head.scalp_triangles();
    for (std::uint32_t k = 0; k < 3; ++k)
        doc.wisps.push_back(test::make_wisp(head, 10 + k, {scalp[2 * k], scalp[2 * k + 1]}));
    return doc;
}

} // namespace

TEST(ParameterRange, ParsesTargetAndRangeAndPrintsItCanonically)
{
    const ParameterRange r = parse_parameter_range("100.density=80:160:20");
    ASSERT_TRUE(r.target.wisp.has_value());
    EXPECT_EQ(*r.target.wisp, 100u);
    EXPECT_EQ(r.target.parameter, SweepParameter::Density);
    EXPECT_EQ(r.start, 80.0);
    EXPECT_EQ(r.stop, 160.0);
    EXPECT_EQ(r.step, 20.0);
    EXPECT_EQ(to_string(r), "100.density=80:160:20");

    const ParameterRange all = parse_parameter_range("all.max_offset=0.10:0.3:5e-2");
    EXPECT_FALSE(all.target.wisp.has_value());
    EXPECT_EQ(to_string(all), "all.max_offset=0.1:0.3:0.05");
    EXPECT_EQ(parse_parameter_range(to_string(all)), all);

    const ParameterRange one = parse_parameter_range("7.samples_per_segment=6");
    EXPECT_EQ(one.start, 6.0);
    EXPECT_EQ(one.stop, 6.0);
    EXPECT_EQ(one.step, 0.0);
    EXPECT_EQ(to_string(one), "7.samples_per_segment=6");
    EXPECT_EQ(range_values(one), std::vector<double>{6.0});
}

TEST(ParameterRange, EveryParameterNameIsKnownAndRoundTrips)
{
    for (const SweepParameter p :
         {SweepParameter::Density, SweepParameter::LengthSd, SweepParameter::MaxOffset,
          SweepParameter::OffsetGrowth, SweepParameter::ShapeVariation,
          SweepParameter::SamplesPerSegment, SweepParameter::CurlRadius, SweepParameter::CurlPitch,
          SweepParameter::WaveAmplitude, SweepParameter::WaveWavelength,
          SweepParameter::TwistTurnsPerCm, SweepParameter::ClumpStrength,
          SweepParameter::ClumpStart, SweepParameter::ClumpExponent, SweepParameter::FrizzAmplitude,
          SweepParameter::FrizzFrequency})
    {
        const std::optional<SweepParameter> back = sweep_parameter_from_string(to_string(p));
        ASSERT_TRUE(back.has_value()) << to_string(p);
        EXPECT_EQ(*back, p);
    }
    EXPECT_FALSE(sweep_parameter_from_string("thickness").has_value());
    EXPECT_FALSE(sweep_parameter_from_string("curl").has_value());
    EXPECT_EQ(to_string(parse_parameter_target("all.curl_radius", "--vary")), "all.curl_radius");
    EXPECT_FALSE(is_length_parameter(SweepParameter::CurlRadius)); // cm in every file version
}

TEST(ApplyParameter, AShapeOperatorsNumberTurnsItsOperatorOnAndIsRangeChecked)
{
    const Head head = test::make_sphere_head(2);
    StyleDocument doc = three_wisps(head);
    const StyleDocument before = doc;
    ASSERT_FALSE(doc.find_wisp(11)->params.shape.any_enabled());
    apply_parameter(doc, ParameterSetting{{11u, SweepParameter::CurlRadius}, 0.7}, "here");
    const ShapeOperators& s = doc.find_wisp(11)->params.shape;
    EXPECT_TRUE(s.curl.enabled);
    EXPECT_EQ(s.curl.radius, 0.7);
    EXPECT_EQ(s.curl.pitch, CurlOperator{}.pitch); // the other numbers as they were
    EXPECT_FALSE(s.wave.enabled || s.twist.enabled || s.clump.enabled || s.frizz.enabled);
    EXPECT_EQ(doc.find_wisp(10)->params, before.find_wisp(10)->params);

    const std::vector<std::pair<SweepParameter, double>> settings = {
        {SweepParameter::CurlPitch, 2.5},      {SweepParameter::WaveAmplitude, 0.3},
        {SweepParameter::WaveWavelength, 6.0}, {SweepParameter::TwistTurnsPerCm, -0.2},
        {SweepParameter::ClumpStrength, 0.8},  {SweepParameter::ClumpStart, 0.4},
        {SweepParameter::ClumpExponent, 2.0},  {SweepParameter::FrizzAmplitude, 0.05},
        {SweepParameter::FrizzFrequency, 3.0}};
    for (const auto& [parameter, value] : settings)
        apply_parameter(doc, ParameterSetting{{std::nullopt, parameter}, value}, "here");
    for (const Wisp& w : doc.wisps)
    {
        const ShapeOperators& o = w.params.shape;
        EXPECT_TRUE(o.curl.enabled && o.wave.enabled && o.twist.enabled && o.clump.enabled &&
                    o.frizz.enabled);
        EXPECT_EQ(o.curl.pitch, 2.5);
        EXPECT_EQ(o.wave.amplitude, 0.3);
        EXPECT_EQ(o.wave.wavelength, 6.0);
        EXPECT_EQ(o.twist.turns_per_cm, -0.2);
        EXPECT_EQ(o.clump.strength, 0.8);
        EXPECT_EQ(o.clump.start, 0.4);
        EXPECT_EQ(o.clump.exponent, 2.0);
        EXPECT_EQ(o.frizz.amplitude, 0.05);
        EXPECT_EQ(o.frizz.frequency, 3.0);
    }

    // Out of range: refused with the wisp named, and the document left as it was.
    const StyleDocument valid = doc;
    for (const auto& [parameter, value] :
         std::vector<std::pair<SweepParameter, double>>{{SweepParameter::ClumpStrength, 1.5},
                                                        {SweepParameter::CurlRadius, -1.0},
                                                        {SweepParameter::ClumpStart, 1.0}})
    {
        try
        {
            apply_parameter(doc, ParameterSetting{{12u, parameter}, value}, "--vary x");
            ADD_FAILURE() << to_string(parameter) << " = " << value << " was accepted";
        }
        catch (const InvalidInputException& e)
        {
            EXPECT_NE(std::string(e.what()).find("--vary x: wisp 12"), std::string::npos)
                << e.what();
        }
        EXPECT_EQ(doc, valid);
    }
}

TEST(ParameterRange, DecimalStepsGiveTheValuesAsTyped)
{
    // (0.3 - 0.1) / 0.05 is 3.9999999999999996 in binary and 0.1 + 0.05 is 0.15000000000000002:
    // the range still has five values, each the double of its decimal.
    EXPECT_EQ(range_values(parse_parameter_range("1.max_offset=0.1:0.3:0.05")),
              (std::vector<double>{0.1, 0.15, 0.2, 0.25, 0.3}));
    EXPECT_EQ(range_values(parse_parameter_range("all.length_sd=0.01:0.05:0.01")),
              (std::vector<double>{0.01, 0.02, 0.03, 0.04, 0.05}));
    EXPECT_EQ(range_values(parse_parameter_range("1.density=80:160:20")),
              (std::vector<double>{80, 100, 120, 140, 160}));
    EXPECT_EQ(range_values(parse_parameter_range("1.offset_growth=0:0.7:0.1")),
              (std::vector<double>{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}));
    // START and STOP are kept exactly, even beyond 12 digits.
    const std::vector<double> v =
        range_values(parse_parameter_range("1.density=1.0000000000001:3.0000000000001:1"));
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(v.front(), 1.0000000000001);
    EXPECT_EQ(v[1], 2.0);
    EXPECT_EQ(v.back(), 3.0000000000001);
}

TEST(ParameterRange, BadTextIsRefusedNamingTheOptionAndTheProblem)
{
    expect_invalid([] { parse_parameter_range("100.density", "--vary"); },
                   {"--vary 100.density:", "WISP.PARAM=START:STOP:STEP"});
    expect_invalid([] { parse_parameter_range("density=80:160:20"); }, {"expected WISP.PARAM"});
    expect_invalid([] { parse_parameter_range("x1.density=80:160:20"); },
                   {"the wisp must be a wisp id or \"all\", got \"x1\""});
    expect_invalid([] { parse_parameter_range("100.thickness=1:2:1"); },
                   {"unknown parameter \"thickness\"", "density, length_sd, max_offset"});
    expect_invalid([] { parse_parameter_range("100.density=80:160"); }, {"got 2 numbers"});
    expect_invalid([] { parse_parameter_range("100.density=80:abc:20"); },
                   {"\"abc\" is not a finite decimal number"});
    expect_invalid([] { parse_parameter_range("100.density=80:160:inf"); }, {"not a finite"});
    expect_invalid([] { parse_parameter_range("100.density=80:160:0"); },
                   {"STEP must be a number > 0"});
    expect_invalid([] { parse_parameter_range("100.density=80:160:-20"); },
                   {"STEP must be a number > 0"});
    expect_invalid([] { parse_parameter_range("100.density=160:80:20"); },
                   {"must not be below START"});
    expect_invalid([] { parse_parameter_range("100.density=80:170:20"); },
                   {"STOP must be START + n STEP", "4.5"});
    expect_invalid([] { parse_parameter_range("100.density=0:2000:0.001"); },
                   {"more than 100000 values"});
    // 1e12 + 1 has 13 significant digits: rounded to 12 it equals its neighbour.
    expect_invalid(
        [] { range_values(parse_parameter_range("1.density=1000000000000:1000000000002:1")); },
        {"values 0 and 1 are both 1e+12", "the step is too small"});
}

TEST(SeedRange, ParsesAndRefuses)
{
    EXPECT_EQ(parse_seed_range("1:3"), (SeedRange{1, 3}));
    EXPECT_EQ(parse_seed_range("1:3").count(), 3u);
    EXPECT_EQ(parse_seed_range("7"), (SeedRange{7, 7}));
    EXPECT_EQ(to_string(SeedRange{1, 3}), "1:3");
    EXPECT_EQ(to_string(SeedRange{7, 7}), "7");
    EXPECT_EQ(parse_seed_range("18446744073709551615").first, 18446744073709551615ull);
    expect_invalid([] { parse_seed_range("3:1"); }, {"--seeds 3:1", "must not be below"});
    expect_invalid([] { parse_seed_range("a:b"); }, {"--seeds a:b", "expected A:B"});
    expect_invalid([] { parse_seed_range("-1"); }, {"expected A:B"});
    expect_invalid([] { parse_seed_range("0:18446744073709551615"); }, {"more than"});
}

TEST(ParameterGrid, RunsAreNumberedLikeNestedLoopsWithTheSeedsInnermost)
{
    const ParameterGrid grid({parse_parameter_range("1.density=10:20:10"),
                              parse_parameter_range("all.length_sd=0.1:0.3:0.1")},
                             SeedRange{5, 6});
    ASSERT_EQ(grid.run_count(), 2u * 3u * 2u);
    std::uint64_t index = 0;
    for (const double density : {10.0, 20.0})
        for (const double sd : {0.1, 0.2, 0.3})
            for (std::uint64_t seed = 5; seed <= 6; ++seed, ++index)
            {
                const SweepRun run = grid.run(index);
                EXPECT_EQ(run.index, index);
                EXPECT_EQ(run.seed, seed);
                ASSERT_EQ(run.settings.size(), 2u);
                EXPECT_EQ(run.settings[0].target, grid.ranges()[0].target);
                EXPECT_EQ(run.settings[0].value, density) << index;
                EXPECT_EQ(run.settings[1].value, sd) << index;
            }
    expect_invalid([&] { grid.run(12); }, {"sweep run 12 is out of range", "12 runs"});
    EXPECT_EQ(varied_wisps(grid.targets()), std::vector<std::uint32_t>{1});
}

TEST(ParameterGrid, RefusesTargetsGivenTwiceAndAllAfterOneWisp)
{
    expect_invalid(
        [] {
            ParameterGrid(
                {parse_parameter_range("1.density=10:20:10"), parse_parameter_range("1.density=5")},
                SeedRange{1, 1});
        },
        {"--vary 1.density=5", "already varied by --vary 1.density=10:20:10"});
    expect_invalid(
        [] {
            ParameterGrid({parse_parameter_range("1.density=10:20:10"),
                           parse_parameter_range("all.density=5")},
                          SeedRange{1, 1});
        },
        {"would overwrite --vary 1.density=10:20:10"});
    // The other order is allowed: all wisps first, then one of them.
    const ParameterGrid ok(
        {parse_parameter_range("all.density=5"), parse_parameter_range("1.density=10:20:10"),
         parse_parameter_range("2.length_sd=0.1"), parse_parameter_range("1.max_offset=0.1")},
        SeedRange{1, 2});
    EXPECT_EQ(ok.run_count(), 4u);
    EXPECT_EQ(varied_wisps(ok.targets()), (std::vector<std::uint32_t>{1, 2}));
    expect_invalid(
        [] {
            ParameterGrid({parse_parameter_range("1.density=0:1000:0.1"),
                           parse_parameter_range("1.length_sd=0:1:0.01")},
                          SeedRange{1, 1000});
        },
        {"more than 10000000 runs"});
}

TEST(ParameterGrid, ValidateChecksEveryValueOnTheStyleNamingTheRange)
{
    const Head head = test::make_sphere_head(2);
    const StyleDocument doc = three_wisps(head);
    ParameterGrid({parse_parameter_range("all.density=0:2000:500"),
                   parse_parameter_range("11.samples_per_segment=1:64:63")},
                  SeedRange{1, 1})
        .validate(doc);
    expect_invalid(
        [&] {
            ParameterGrid({parse_parameter_range("11.density=1000:3000:1000")}, SeedRange{1, 1})
                .validate(doc);
        },
        {"--vary 11.density=1000:3000:1000", "wisp 11 \"w11\"",
         "density: must be a number in [0, 2000], got 3000"});
    expect_invalid(
        [&] {
            ParameterGrid({parse_parameter_range("all.length_sd=0.5:1.5:0.5")}, SeedRange{1, 1})
                .validate(doc);
        },
        {"--vary all.length_sd=0.5:1.5:0.5", "length_sd: must be a number in [0, 1], got 1.5"});
    expect_invalid(
        [&] {
            ParameterGrid({parse_parameter_range("99.density=10")}, SeedRange{1, 1}).validate(doc);
        },
        {"--vary 99.density=10", "no wisp with id 99"});
    expect_invalid(
        [&] {
            ParameterGrid({parse_parameter_range("all.samples_per_segment=2:3:0.5")},
                          SeedRange{1, 1})
                .validate(doc);
        },
        {"samples_per_segment must be a whole number, got 2.5"});
}

TEST(ApplyParameter, SetsTheFieldOfOneWispOrOfEveryWispAndNothingOnError)
{
    const Head head = test::make_sphere_head(2);
    StyleDocument doc = three_wisps(head);
    const StyleDocument before = doc;
    apply_parameter(doc, ParameterSetting{{11u, SweepParameter::MaxOffset}, 0.42}, "here");
    EXPECT_EQ(doc.find_wisp(11)->params.max_offset, 0.42);
    EXPECT_EQ(doc.find_wisp(10)->params, before.find_wisp(10)->params);
    apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::SamplesPerSegment}, 7.0},
                    "here");
    for (const Wisp& w : doc.wisps)
        EXPECT_EQ(w.params.samples_per_segment, 7);
    apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::Density}, 50.0}, "here");
    apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::LengthSd}, 0.25}, "here");
    apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::OffsetGrowth}, 0.125},
                    "here");
    apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::ShapeVariation}, 0.0625},
                    "here");
    for (const Wisp& w : doc.wisps)
    {
        EXPECT_EQ(w.params.density, 50.0);
        EXPECT_EQ(w.params.length_sd, 0.25);
        EXPECT_EQ(w.params.offset_growth, 0.125);
        EXPECT_EQ(w.params.shape_variation, 0.0625);
    }

    const StyleDocument valid = doc;
    expect_invalid(
        [&] {
            apply_parameter(doc, ParameterSetting{{std::nullopt, SweepParameter::Density}, -1.0},
                            "--vary x");
        },
        {"--vary x: wisp 10 \"w10\": density: must be a number in [0, 2000], got -1"});
    EXPECT_EQ(doc, valid);

    // Later settings win; apply_settings leaves its input alone.
    const StyleDocument varied =
        apply_settings(valid, {ParameterSetting{{std::nullopt, SweepParameter::Density}, 10.0},
                               ParameterSetting{{12u, SweepParameter::Density}, 20.0}});
    EXPECT_EQ(varied.find_wisp(10)->params.density, 10.0);
    EXPECT_EQ(varied.find_wisp(12)->params.density, 20.0);
    EXPECT_EQ(valid.find_wisp(12)->params.density, 50.0);
}
