// Each model, compiled by MuJoCo 2.2.2, reproduces every quantity of its reference dump
// (tests/mujoco_env/reference/<task>.txt, the compiled Gym model it was authored from):
// record by record, in order, names ignored, numbers within a relative 1e-6.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "model_dump.hpp"
#include "mujoco_env/mujoco_base.hpp"

namespace mdpo::env {
namespace {

struct Rec {
  std::string head;  // "body 3"
  std::map<std::string, std::string> fields;
};

std::vector<Rec> parse(std::istream& in) {
  std::vector<Rec> recs;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Rec r;
    std::string tok;
    s >> r.head;
    while (s >> tok) {
      const auto eq = tok.find('=');
      if (eq == std::string::npos) {
        r.head += " " + tok;  // the index
      } else {
        r.fields[tok.substr(0, eq)] = tok.substr(eq + 1);
      }
    }
    recs.push_back(r);
  }
  return recs;
}

bool is_name(const std::string& key) {
  return key == "name" || (key.size() > 5 && key.compare(key.size() - 5, 5, "_name") == 0);
}

// Compares two comma-separated values: numbers within rel 1e-6 (abs 1e-12), others exactly.
bool same(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string x, y;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, x, ',')),
               gb = static_cast<bool>(std::getline(sb, y, ','));
    if (ga != gb) return false;
    if (!ga) return true;
    char* ex = nullptr;
    char* ey = nullptr;
    const double vx = std::strtod(x.c_str(), &ex), vy = std::strtod(y.c_str(), &ey);
    if (*ex || *ey) {
      if (x != y) return false;
    } else if (std::abs(vx - vy) > 1e-6 * std::max(std::abs(vx), std::abs(vy)) + 1e-12) {
      return false;
    }
  }
}

void check_model(const std::string& task, const std::string& model_file) {
  std::ifstream ref_file(std::string(MDPO_TEST_REFERENCE_DIR) + "/" + task + ".txt");
  REQUIRE(ref_file.good());
  const std::vector<Rec> want = parse(ref_file);
  const std::shared_ptr<const mjModel> model = embedded_model(model_file);
  std::istringstream ours(dump_model(model.get()));
  // The one difference allowed: a camera named "fixed", mdpo's still view for videos of the tasks
  // Gym renders with a free camera; cameras change nothing else of the compiled model.
  const int added_cameras = mj_name2id(model.get(), mjOBJ_CAMERA, "fixed") >= 0 ? 1 : 0;
  const std::vector<Rec> got = parse(ours);
  REQUIRE(got.size() == want.size());
  int compared = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    INFO(task << ": record " << want[i].head);
    REQUIRE(got[i].head == want[i].head);
    for (const auto& field : want[i].fields) {
      // Named, not a structured binding: doctest's macros capture them in lambdas (clang 14).
      const std::string& key = field.first;
      const auto& value = field.second;
      if (is_name(key)) continue;
      INFO("field " << key);
      REQUIRE(got[i].fields.count(key) == 1);
      const std::string want_value =
          key == "ncam" ? std::to_string(std::stoi(value) + added_cameras) : value;
      CHECK_MESSAGE(same(got[i].fields.at(key), want_value),
                    "ours " << got[i].fields.at(key) << ", reference " << value);
      ++compared;
    }
  }
  CHECK(compared > 100);
}

TEST_CASE("walker2d.xml reproduces Gym's compiled Walker2d") {
  check_model("walker2d", "walker2d.xml");
}
TEST_CASE("hopper.xml reproduces Gym's compiled Hopper") { check_model("hopper", "hopper.xml"); }
TEST_CASE("inverted_pendulum.xml reproduces Gym's compiled InvertedPendulum") {
  check_model("inverted_pendulum", "inverted_pendulum.xml");
}
TEST_CASE("half_cheetah.xml reproduces Gym's compiled HalfCheetah") {
  check_model("half_cheetah", "half_cheetah.xml");
}
TEST_CASE("ant.xml reproduces Gym's compiled Ant") { check_model("ant", "ant.xml"); }
TEST_CASE("humanoid.xml reproduces Gym's compiled Humanoid, tendons included") {
  check_model("humanoid", "humanoid.xml");
}
TEST_CASE("swimmer.xml reproduces Gym's compiled Swimmer") {
  check_model("swimmer", "swimmer.xml");
}
TEST_CASE(
    "inverted_double_pendulum.xml reproduces Gym's compiled InvertedDoublePendulum, site "
    "included") {
  check_model("inverted_double_pendulum", "inverted_double_pendulum.xml");
}
TEST_CASE("reacher.xml reproduces Gym's compiled Reacher") {
  check_model("reacher", "reacher.xml");
}

}  // namespace
}  // namespace mdpo::env
