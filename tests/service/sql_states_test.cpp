// The store's SQL names states by the contract's enum names (server/sql_states.h).
#include "sql_states.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "furrow/v1/study_service.pb.h"

using furrow::server::with_state_numbers;

TEST(SqlStates, NamesBecomeTheEnumsNumbers) {
  EXPECT_EQ(with_state_numbers("UPDATE runs SET state = RUN_STATE_SUCCEEDED WHERE state IN "
                               "(RUN_STATE_QUEUED, RUN_STATE_LEASED)"),
            "UPDATE runs SET state = " + std::to_string(furrow::v1::RUN_STATE_SUCCEEDED) +
                " WHERE state IN (" + std::to_string(furrow::v1::RUN_STATE_QUEUED) + ", " +
                std::to_string(furrow::v1::RUN_STATE_LEASED) + ")");
  // Study states are the StudyState enum's: RUNNING exists there, not in RunState.
  EXPECT_EQ(with_state_numbers("state=STUDY_STATE_RUNNING;"),
            "state=" + std::to_string(furrow::v1::STUDY_STATE_RUNNING) + ";");
  // Only whole identifiers: a column or text that merely contains the prefix is left alone.
  EXPECT_EQ(with_state_numbers("SELECT MY_RUN_STATE_X, 'x'"), "SELECT MY_RUN_STATE_X, 'x'");
}

TEST(SqlStates, AnUnknownStateNameIsAnError) {
  EXPECT_THROW(with_state_numbers("state = RUN_STATE_RUNNING"), std::logic_error);  // a study's
  EXPECT_THROW(with_state_numbers("state = STUDY_STATE_SUCEEDED"), std::logic_error);
}
