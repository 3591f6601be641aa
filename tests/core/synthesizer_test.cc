#include "lipcart/synthesizer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "test_models.h"

// Counts heap allocations so a test can prove the per-frame path makes none. GCC cannot
// see that the replaced new and delete pair malloc with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace lipcart {
namespace {

using testing::TinySynthesizer;

PhoneId Id(const char* name) { return *DefaultEnglishPhoneSet().Find(name); }

// Frame n of the 59.94 Hz grid in ticks, exactly: n * 1001 / 60000 s.
constexpr Ticks FrameTicks(int64_t n) { return n * 1001 * kTicksPerSecond / 60000; }

std::vector<TimedPhone> RandomPhones(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> phone(0, DefaultEnglishPhoneSet().size() - 1);
  std::uniform_int_distribution<Ticks> dur(300'000, 2'500'000);  // 30-250 ms
  std::vector<TimedPhone> out;
  Ticks t = 0;
  for (int i = 0; i < n; ++i) {
    const Ticks d = dur(rng);
    out.push_back({phone(rng), t, t + d});
    t += d;
  }
  return out;
}

TEST(FrameRate, FrameTimesAreExactMultiplesOf1001Over60000) {
  const FrameRate r;
  EXPECT_EQ(r.FrameSeconds(60), 1.001);
  EXPECT_EQ(r.FrameSeconds(6'000'000), 100'100.0);
  EXPECT_EQ(r.FrameSeconds(123457), 123457.0 * 1001.0 / 60000.0);
  // Frame count covers [0, end] inclusive of frame 0.
  EXPECT_EQ(r.FramesCovering(0), 1);
  EXPECT_EQ(r.FramesCovering(FrameTicks(60)), 61);
  EXPECT_EQ(r.FramesCovering(FrameTicks(60) - 1), 60);
  EXPECT_EQ(r.FramesCovering(kTicksPerSecond), 60);             // floor(59.94) + 1
  EXPECT_EQ(r.FramesCovering(3600 * kTicksPerSecond), 215785);  // floor(215784.2) + 1
}

TEST(FrameRate, ParsesDecimalAndRationalRates) {
  FrameRate r;
  ASSERT_TRUE(ParseFrameRate("59.94", &r));
  EXPECT_EQ(r, (FrameRate{60000, 1001}));
  ASSERT_TRUE(ParseFrameRate("60000/1001", &r));
  EXPECT_EQ(r, (FrameRate{60000, 1001}));
  ASSERT_TRUE(ParseFrameRate("100", &r));
  EXPECT_EQ(r, (FrameRate{100, 1}));
  ASSERT_TRUE(ParseFrameRate("29.97", &r));
  EXPECT_EQ(r, (FrameRate{30000, 1001}));
  ASSERT_TRUE(ParseFrameRate("59.945", &r));
  EXPECT_EQ(r, (FrameRate{11989, 200}));  // not silently 59.94
  for (const char* bad : {"", "abc", "0", "-5", "1/0", "60/", "nan", "1e9", "0.0001"}) {
    EXPECT_FALSE(ParseFrameRate(bad, &r)) << bad;
  }
}

TEST(Synthesis, FrameCountIsFloorOfEndTimesRatePlusOne) {
  auto synth = TinySynthesizer();
  for (Ticks end : {FrameTicks(1), FrameTicks(37), FrameTicks(37) + 1, Ticks{12'345'678}}) {
    auto frames = SynthesizeFrames(synth, {{Id("aa"), 0, end}});
    ASSERT_TRUE(frames.ok());
    EXPECT_EQ(static_cast<int64_t>(frames->size()) / 9, FrameRate{}.FramesCovering(end));
  }
}

TEST(Synthesis, PlacesEachTargetAtItsRelativeTime) {
  auto synth = TinySynthesizer();
  // "aa" over frames [0, 60): relative time 0.5 -> frame 30 exactly; "t" before "uw" has
  // relative time 0.3 and target (30, 30).
  const std::vector<TimedPhone> phones = {{Id("aa"), 0, FrameTicks(60)},
                                          {Id("t"), FrameTicks(60), FrameTicks(160)},
                                          {Id("uw"), FrameTicks(160), FrameTicks(200)}};
  auto frames = SynthesizeFrames(synth, phones);
  ASSERT_TRUE(frames.ok());
  const float aa = static_cast<float>(Id("aa"));
  EXPECT_FLOAT_EQ((*frames)[30 * 9 + 1], 2.0f + aa);         // marker A y = mean + c0
  EXPECT_FLOAT_EQ((*frames)[30 * 9 + 4], 5.0f - 0.5f * aa);  // marker B y = mean + c1
  EXPECT_FLOAT_EQ((*frames)[90 * 9 + 1], 2.0f + 30.0f);      // 60 + 0.3 * 100
  EXPECT_FLOAT_EQ((*frames)[30 * 9 + 0], 1.0f);              // x never moves
}

TEST(Synthesis, AsksTheTreeAboutTheRightContext) {
  auto synth = TinySynthesizer();
  auto rounded = SynthesizeFrames(
      synth, {{Id("t"), 0, FrameTicks(100)}, {Id("uw"), FrameTicks(100), FrameTicks(150)}});
  auto spread = SynthesizeFrames(
      synth, {{Id("t"), 0, FrameTicks(100)}, {Id("iy"), FrameTicks(100), FrameTicks(150)}});
  EXPECT_FLOAT_EQ((*rounded)[30 * 9 + 1], 32.0f);
  EXPECT_FLOAT_EQ((*spread)[70 * 9 + 1], 2.0f - 30.0f);
}

TEST(Synthesis, IncrementalOutputEqualsWholeSequenceOutputExactly) {
  auto synth = TinySynthesizer();
  for (uint32_t seed : {1u, 2u, 3u}) {
    const auto phones = RandomPhones(300, seed);
    for (auto mode : {Interpolation::kCatmullRom, Interpolation::kLinear}) {
      SynthesisOptions opt;
      opt.interpolation = mode;
      opt.silence_hold_min_s = seed == 2 ? 0.1 : 0.0;
      auto whole = SynthesizeFrames(synth, phones, opt);
      ASSERT_TRUE(whole.ok());
      auto stream = SynthesisStream::Create(synth, opt).value();
      std::vector<float> inc, frame(9);
      int64_t early = 0;
      for (const auto& p : phones) {
        ASSERT_TRUE(stream->Push(p).ok());
        while (stream->Next(frame.data())) {
          inc.insert(inc.end(), frame.begin(), frame.end());
          ++early;
        }
      }
      ASSERT_TRUE(stream->Finish().ok());
      while (stream->Next(frame.data())) inc.insert(inc.end(), frame.begin(), frame.end());
      ASSERT_EQ(inc.size(), whole->size());
      EXPECT_EQ(std::memcmp(inc.data(), whole->data(), inc.size() * sizeof(float)), 0);
      // Most frames came out before the input ended (bounded look-ahead).
      EXPECT_GT(early, static_cast<int64_t>(inc.size() / 9) * 9 / 10);
      EXPECT_TRUE(stream->done());
    }
  }
}

TEST(Synthesis, FramesAreFinalOnceTwoFurtherTargetsAreKnown) {
  auto synth = TinySynthesizer();
  auto stream = SynthesisStream::Create(synth).value();
  const std::vector<TimedPhone> phones = {{Id("aa"), 0, 1234567},
                                          {Id("b"), 1234567, 2345678},
                                          {Id("iy"), 2345678, 3456789},
                                          {Id("m"), 3456789, 4567890}};
  ASSERT_TRUE(stream->Push(phones[0]).ok());
  EXPECT_EQ(stream->FramesReady(), 0);  // target 0 needs phone 1 as right context
  ASSERT_TRUE(stream->Push(phones[1]).ok());
  // Target 0 is known: frames up to it are held at it and final.
  const double t0 =
      TicksToSeconds(phones[0].start) + 0.5 * TicksToSeconds(phones[0].end - phones[0].start);
  EXPECT_EQ(stream->FramesReady(), static_cast<int64_t>(t0 * FrameRate{}.hz()) + 1);
  ASSERT_TRUE(stream->Push(phones[2]).ok());
  ASSERT_TRUE(stream->Push(phones[3]).ok());
  // Targets 0, 1, 2 known: frames before target 1 are final.
  const double t1 =
      TicksToSeconds(phones[1].start) + 0.5 * TicksToSeconds(phones[1].end - phones[1].start);
  EXPECT_EQ(stream->FramesReady(), static_cast<int64_t>(std::ceil(t1 * FrameRate{}.hz())));
}

TEST(Synthesis, PullingFramesAllocatesNothing) {
  auto synth = TinySynthesizer();
  auto stream = SynthesisStream::Create(synth).value();
  for (const auto& p : RandomPhones(2000, 5)) ASSERT_TRUE(stream->Push(p).ok());
  ASSERT_TRUE(stream->Finish().ok());
  std::vector<float> frame(9);
  const long before = g_allocations.load();
  int64_t n = 0;
  while (stream->Next(frame.data())) ++n;
  EXPECT_GT(n, 10000);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(Synthesis, MarkerSubsetSelectsTheSameValuesAsTheFullFrame) {
  auto synth = TinySynthesizer();
  const auto phones = RandomPhones(20, 6);
  SynthesisOptions opt;
  opt.markers = {2, 0};
  auto full = SynthesizeFrames(synth, phones);
  auto sub = SynthesizeFrames(synth, phones, opt);
  ASSERT_EQ(sub->size() * 3, full->size() * 2);
  for (size_t f = 0; f < full->size() / 9; ++f) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ((*sub)[f * 6 + a], (*full)[f * 9 + 6 + a]);
      EXPECT_EQ((*sub)[f * 6 + 3 + a], (*full)[f * 9 + a]);
    }
  }
}

TEST(Synthesis, WholeSequenceSynthesisRefusesMoreFramesThanItsLimit) {
  auto synth = TinySynthesizer();
  SynthesisOptions opt;
  opt.max_whole_sequence_frames = 100;
  auto r = SynthesizeFrames(synth, {{Id("aa"), 0, 10 * kTicksPerSecond}}, opt);
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(r.status().message().find("600 frames"), std::string::npos) << r.status().message();
}

TEST(Synthesis, OutputRateChangesTheFrameGrid) {
  auto synth = TinySynthesizer();
  SynthesisOptions opt;
  opt.output_rate = FrameRate{25, 1};
  auto frames = SynthesizeFrames(synth, {{Id("aa"), 0, 2 * kTicksPerSecond}}, opt);
  EXPECT_EQ(frames->size(), 51u * 9);
}

TEST(Synthesis, RejectsBadPhonesNamingTheirIndex) {
  auto synth = TinySynthesizer();
  struct Case {
    std::vector<TimedPhone> phones;
    const char* expect;
  } cases[] = {
      {{{Id("aa"), 0, 100}, {Id("b"), 200, 300}}, "phone 1 ('b'): start 0.0000200 s leaves a gap"},
      {{{Id("aa"), 0, 100}, {Id("b"), 50, 300}}, "phone 1 ('b'): start 0.0000050 s overlaps"},
      {{{Id("aa"), 0, 100}, {Id("b"), 100, 100}},
       "phone 1 ('b'): end 0.0000100 s is not after start"},
      {{{Id("aa"), 100, 50}}, "phone 0 ('aa'): end"},
      {{{Id("aa"), -10, 50}}, "phone 0 ('aa'): negative start"},
      {{{Id("aa"), 0, 100}, {999, 100, 200}}, "phone 1: phone id 999 is outside the phone set"},
      {{{Id("aa"), 0, kMaxPhoneTime + 1}}, "exceeds the limit"},
      {{}, "no phones"},
  };
  for (const auto& c : cases) {
    auto r = SynthesizeFrames(synth, c.phones);
    ASSERT_FALSE(r.ok()) << c.expect;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.expect), std::string::npos)
        << r.status().message() << "\n  should contain: " << c.expect;
  }
}

TEST(Synthesis, RejectedPhoneLeavesTheStreamUsable) {
  auto synth = TinySynthesizer();
  auto stream = SynthesisStream::Create(synth).value();
  ASSERT_TRUE(stream->Push("aa", 0, 1000).ok());
  auto st = stream->Push("zz", 1000, 2000);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("phone 1: unknown phone 'zz'"), std::string::npos) << st.message();
  EXPECT_TRUE(stream->Push("B", 1000, 2000).ok());
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(stream->Finish().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(stream->Push("b", 2000, 3000).code(), StatusCode::kFailedPrecondition);
}

TEST(Synthesis, RejectsBadOptions) {
  auto synth = TinySynthesizer();
  SynthesisOptions opt;
  opt.markers = {3};
  EXPECT_NE(SynthesisStream::Create(synth, opt).status().message().find("markers[0] = 3"),
            std::string::npos);
  opt = {};
  opt.articulation_gain = std::nan("");
  EXPECT_FALSE(SynthesisStream::Create(synth, opt).ok());
  opt = {};
  opt.output_rate = FrameRate{0, 1};
  EXPECT_FALSE(SynthesisStream::Create(synth, opt).ok());
  opt = {};
  opt.min_relative_time = 0;
  EXPECT_FALSE(SynthesisStream::Create(synth, opt).ok());
}

TEST(Synthesis, SilenceHoldPlacesTheRestPoseTwice) {
  auto synth = TinySynthesizer();
  SynthesisOptions opt;
  opt.silence_hold_min_s = 0.3;
  const std::vector<TimedPhone> phones = {{Id("aa"), 0, FrameTicks(30)},
                                          {Id("sil"), FrameTicks(30), FrameTicks(150)},
                                          {Id("aa"), FrameTicks(150), FrameTicks(180)}};
  auto frames = SynthesizeFrames(synth, phones, opt);
  // Between the two silence knots (0.12 s = ~7.2 frames inside each edge) the pose is flat.
  const float sil = 2.0f + static_cast<float>(Id("sil"));
  for (int f = 40; f <= 140; ++f) EXPECT_FLOAT_EQ((*frames)[f * 9 + 1], sil) << f;
}

}  // namespace
}  // namespace lipcart
