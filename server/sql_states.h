#pragma once
// Run and study states in SQL by their contract names: the store's statements say
// `state = RUN_STATE_SUCCEEDED` (runs) or `state IN (STUDY_STATE_QUEUED, STUDY_STATE_RUNNING)`
// (studies), and the numbers stored come from the generated furrow.v1.RunState / StudyState
// enums, their one home. Every statement the store prepares or executes passes through here.
#include <string>
#include <string_view>

namespace furrow::server {

// `sql` with each RUN_STATE_* and STUDY_STATE_* identifier replaced by its enum number; throws
// std::logic_error naming an identifier the enums do not have (a typo in a statement).
std::string with_state_numbers(std::string_view sql);

}  // namespace furrow::server
