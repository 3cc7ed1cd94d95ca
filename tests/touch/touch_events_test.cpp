// The touch event generator: down, periodic holds, up; the zone of the down kept; Finish.
#include "touchtrack/touch/touch_events.h"

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

TouchResult Frame(bool touching, int zone, float x = 0.0F) {
  TouchResult result;
  result.valid = true;
  result.finger_found = touching;
  result.touching = touching;
  result.contact = touching;
  result.zone_id = zone;
  if (touching) result.contact_model_m = Eigen::Vector3f(x, 0.0F, 0.0F);
  return result;
}

struct Log {
  std::vector<TouchEvent> events;
  std::vector<int> frames;
};

// Feeds `touching` per frame at 30 Hz.
Log Feed(TouchEventGenerator& generator, const std::vector<TouchResult>& results) {
  Log log;
  for (std::size_t i = 0; i < results.size(); ++i) {
    for (const TouchEvent& e : generator.Update(results[i], static_cast<double>(i) / 30.0)) {
      log.events.push_back(e);
      log.frames.push_back(static_cast<int>(i));
    }
  }
  return log;
}

TEST(TouchEventsTest, DownHoldsEveryHalfSecondAndUpWithDuration) {
  std::vector<TouchResult> results(3, Frame(false, kNoZone));
  for (int i = 0; i < 40; ++i) results.push_back(Frame(true, 2, 0.001F * static_cast<float>(i)));
  results.push_back(Frame(false, kNoZone));
  TouchEventGenerator generator;
  const Log log = Feed(generator, results);
  ASSERT_EQ(log.events.size(), 4U);  // down at 3, holds at 18 and 33, up at 43
  EXPECT_EQ(log.events[0].type, TouchEvent::Type::kDown);
  EXPECT_EQ(log.frames[0], 3);
  EXPECT_DOUBLE_EQ(log.events[0].duration_s, 0.0);
  EXPECT_EQ(log.events[1].type, TouchEvent::Type::kHold);
  EXPECT_EQ(log.frames[1], 18);
  EXPECT_NEAR(log.events[1].duration_s, 0.5, 1e-9);
  EXPECT_EQ(log.frames[2], 33);
  EXPECT_EQ(log.events[3].type, TouchEvent::Type::kUp);
  EXPECT_EQ(log.frames[3], 43);
  EXPECT_NEAR(log.events[3].duration_s, 40.0 / 30.0, 1e-9);
  for (const TouchEvent& e : log.events) EXPECT_EQ(e.zone_id, 2);
  EXPECT_NEAR(log.events[3].contact_model_m.x(), 0.039F, 1e-6F);  // the last contact seen
  EXPECT_EQ(TouchEventTypeName(log.events[0].type), "touch_down");
  EXPECT_EQ(TouchEventTypeName(log.events[1].type), "touch_hold");
  EXPECT_EQ(TouchEventTypeName(log.events[3].type), "touch_up");
}

TEST(TouchEventsTest, AHeldTouchKeepsTheZoneOfItsDown) {
  std::vector<TouchResult> results = {Frame(true, 1), Frame(true, 3), Frame(true, 3), Frame(false, kNoZone)};
  TouchEventGenerator generator;
  const Log log = Feed(generator, results);
  ASSERT_EQ(log.events.size(), 2U);
  EXPECT_EQ(log.events[0].zone_id, 1);
  EXPECT_EQ(log.events[1].zone_id, 1);
}

TEST(TouchEventsTest, NoTouchNoEventsAndFinishEndsATouch) {
  TouchEventGenerator generator;
  EXPECT_TRUE(Feed(generator, std::vector<TouchResult>(50, Frame(false, kNoZone))).events.empty());
  EXPECT_TRUE(generator.Finish(2.0).empty());
  (void)generator.Update(Frame(true, 4), 3.0);
  EXPECT_TRUE(generator.touching());
  const std::vector<TouchEvent> end = generator.Finish(3.25);
  ASSERT_EQ(end.size(), 1U);
  EXPECT_EQ(end[0].type, TouchEvent::Type::kUp);
  EXPECT_EQ(end[0].zone_id, 4);
  EXPECT_NEAR(end[0].duration_s, 0.25, 1e-12);
  EXPECT_FALSE(generator.touching());
}

TEST(TouchEventsTest, TwoTouchesAreTwoDownUpPairs) {
  std::vector<TouchResult> results;
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 5; ++i) results.push_back(Frame(true, k));
    for (int i = 0; i < 5; ++i) results.push_back(Frame(false, kNoZone));
  }
  TouchEventGenerator generator;
  const Log log = Feed(generator, results);
  ASSERT_EQ(log.events.size(), 4U);
  EXPECT_EQ(log.events[0].zone_id, 0);
  EXPECT_EQ(log.events[2].type, TouchEvent::Type::kDown);
  EXPECT_EQ(log.events[2].zone_id, 1);
}

TEST(TouchEventsTest, BadHoldIntervalThrowsNamingTheField) {
  TouchEventParams params;
  params.hold_interval_s = 0.0;
  try {
    const TouchEventGenerator generator(params);
    FAIL() << "no Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("touch.events.hold_interval_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace touchtrack
