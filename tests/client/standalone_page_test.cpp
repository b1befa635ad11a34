// The CLI's standalone files (client/standalone_page.h): the dashboard's page with every asset
// inlined, so that it opens offline, and the answers embedded so that nothing in them can end the
// <script> early. The pages drawing from them are checked in a browser (tests/dashboard).
#include "standalone_page.h"

#include <gtest/gtest.h>

#include <string>

#include "dashboard_assets.h"
#include "furrow/v1/study_service.pb.h"
#include "standalone_embed.h"

namespace {

using furrow::client::Embed;
using furrow::client::standalone_page;
using nlohmann::json;

TEST(StandalonePage, InlinesEveryScriptAndStylesheetOfThePage) {
  const std::string page(furrow::client::dashboard_asset("study.html"));
  ASSERT_NE(page.find("<script src=\"/static/js/study.js\"></script>"), std::string::npos);
  const std::string html = standalone_page("study.html", "t", Embed{});
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  EXPECT_EQ(html.find("<link rel=\"stylesheet\" href="), std::string::npos);
  // The page's own script and uPlot are in the file, in the page's order (uPlot first).
  const auto study_js = std::string(furrow::client::dashboard_asset("/static/js/study.js"));
  const auto at_study = html.find(study_js.substr(0, 200));
  const auto at_uplot = html.find("uPlot");
  ASSERT_NE(at_study, std::string::npos);
  ASSERT_NE(at_uplot, std::string::npos);
  EXPECT_LT(at_uplot, at_study);
  EXPECT_NE(html.find("<title>t</title>"), std::string::npos);
  EXPECT_THROW(standalone_page("nope.html", "t", Embed{}), std::invalid_argument);
}

TEST(StandalonePage, AnswersComeBackExactlyAndCannotCloseTheScript) {
  Embed e;
  e.made_by = "test";
  const std::string hostile = "</script><script>alert(1)</script> <!-- & \"quotes\"";
  e.answers["/api/x"] = {{"name", hostile}};
  e.params = {{"id", "st-1"}};
  const std::string html = standalone_page("study.html", "a <b> title", e);
  EXPECT_EQ(html.find("alert(1)</script>"), std::string::npos);
  EXPECT_NE(html.find("<title>a &lt;b&gt; title</title>"), std::string::npos);
  const json back = furrow::test::standalone_embed(html);
  ASSERT_TRUE(back.is_object());
  EXPECT_EQ(back["answers"]["/api/x"]["name"], hostile);
  EXPECT_EQ(back["params"]["id"], "st-1");
  EXPECT_EQ(back["made_by"], "test");
}

TEST(StandalonePage, MessagesCarryTheProtosNamesAndEveryDefaultField) {
  furrow::v1::Run run;
  run.set_run_id("st-1-r0");
  run.mutable_spec()->mutable_tool()->mutable_hoe()->set_preset("triple_shoot");
  const json j = furrow::client::message_json(run);
  EXPECT_EQ(j["run_id"], "st-1-r0");
  EXPECT_EQ(j["spec"]["tool"]["hoe"]["preset"], "triple_shoot");
  EXPECT_FALSE(j["spec"]["tool"].contains("disc"));  // a oneof: only the member that is set
  EXPECT_EQ(j["state"], "RUN_STATE_UNSPECIFIED");    // enums by name, defaults printed
  EXPECT_EQ(j["attempts"], 0);
  const json c = furrow::client::contract_tables();
  ASSERT_TRUE(c["messages"].contains("RunSummary"));
  const json& first = c["messages"]["RunSummary"][0];
  EXPECT_EQ(first["name"], "draft_n");
  EXPECT_EQ(first["type"], "TYPE_MESSAGE");
  EXPECT_EQ(first["message"], "Stat");
  EXPECT_EQ(c["enums"]["RunState"][0], "RUN_STATE_UNSPECIFIED");
}

}  // namespace
