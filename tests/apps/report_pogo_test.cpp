// `lvstab report`'s POGO section is `lvstab pogo`'s analysis (pogo::analyze(vehicle,
// overrides): the same reduction and feed-system reach): the roots drawn in the report's root
// map equal `lvstab pogo --method exact --json`'s eigenvalues to the last digit, kind by kind,
// and every warning of the analysis is in the section's text.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using nlohmann::json;

json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

using RootsByKind = std::map<std::string, std::vector<std::pair<double, double>>>;

RootsByKind pogoRoots(const json& pogo) {
  RootsByKind out;
  for (const json& e : pogo["eigenvalues"]) {
    out[e["kind"].get<std::string>()].emplace_back(e["real"].get<double>(),
                                                   e["imag"].get<double>());
  }
  return out;
}

/// The traces of the report's root map, named as the JSON's kinds ("band", ...).
RootsByKind reportRoots(const json& figure) {
  RootsByKind out;
  for (const json& t : figure["traces"]) {
    const std::vector<double> x = t["x"].get<std::vector<double>>();
    const std::vector<double> y = t["y"].get<std::vector<double>>();
    for (std::size_t i = 0; i < x.size(); ++i) out[t["name"]].emplace_back(x[i], y[i]);
  }
  return out;
}

TEST(ReportPogo, TheReportsRootsAndWarningsAreThoseOfLvstabPogo) {
  const auto dir = testing::makeTempDir("report_pogo");
  const std::string model = testing::sourcePath("examples/stage1_60s.yaml").string();
  const testing::ProgramRun report =
      testing::runLvstab({"report", model, "--output", (dir / "r.html").string(), "--json",
                          (dir / "r.json").string()});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const testing::ProgramRun pogo =
      testing::runLvstab({"pogo", model, "--method", "exact", "--json", (dir / "p.json").string()});
  ASSERT_EQ(pogo.exit_code, 0) << pogo.err;
  const json r = readJson(dir / "r.json");
  const json p = readJson(dir / "p.json");
  const json& section = r["sections"][0];
  ASSERT_EQ(section["title"].get<std::string>().rfind("POGO", 0), 0U);
  const json* root_map = nullptr;
  for (const json& f : section["figures"]) {
    if (f["id"] == "pogo-root-map") root_map = &f;
  }
  ASSERT_NE(root_map, nullptr);
  RootsByKind drawn = reportRoots(*root_map);
  const RootsByKind solved = pogoRoots(p);
  ASSERT_FALSE(solved.empty());
  for (const auto& [kind, roots] : solved) EXPECT_EQ(drawn[kind], roots) << kind;
  for (const json& w : p["warnings"]) {
    EXPECT_NE(section["text"].get<std::string>().find(w.get<std::string>()), std::string::npos)
        << w;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lvstab
