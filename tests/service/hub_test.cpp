// The watch fan-out never blocks a publisher: a watcher whose bounded queue is full is dropped,
// and the others keep receiving.
#include "hub.h"

#include <gtest/gtest.h>

TEST(Hub, SlowWatcherIsDroppedAndOthersKeepReceiving) {
  furrow::server::Hub hub(4);
  auto slow = hub.subscribe("s", true);
  auto fast = hub.subscribe("s", true);
  furrow::v1::StudyEvent e;
  e.mutable_run()->set_run_id("r");
  int received = 0;
  for (int i = 0; i < 10; ++i) {
    hub.publish("s", e);  // returns at once whatever the watchers do
    furrow::v1::StudyEvent got;
    while (furrow::server::Hub::next(*fast, &got, 0)) ++received;
  }
  EXPECT_EQ(received, 10);
  EXPECT_TRUE(slow->dropped);
  EXPECT_FALSE(fast->dropped);
  // Samples go only to watchers that asked for them.
  auto plain = hub.subscribe("s", false);
  furrow::v1::StudyEvent samples;
  samples.mutable_samples()->set_run_id("r");
  hub.publish("s", samples);
  furrow::v1::StudyEvent got;
  EXPECT_FALSE(furrow::server::Hub::next(*plain, &got, 0));
  EXPECT_TRUE(furrow::server::Hub::next(*fast, &got, 0));
}
