#include "findpath/io/results.hpp"

#include "findpath/core/format.hpp"
#include "findpath/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace findpath {

namespace {

using json = nlohmann::ordered_json;

void appendNumber(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

json clearanceJson(const Clearance& c, double step) {
  if (!c.known()) return nullptr;
  return {{"value", c.value}, {"a", c.a}, {"b", c.b}, {"t", onStepGrid(c.t, step)}};
}

json vec3(const Eigen::Vector3d& v) {
  return {v(0), v(1), v(2)};
}

}  // namespace

std::string trajectoryCsv(const Model& m, const Trajectory& tr) {
  std::string out = "t,object,x,y,z,vx,vy,vz,ux,uy,uz\n";
  const int n = m.objectCount();
  out.reserve(out.size() + static_cast<size_t>(tr.samples()) * n * 160);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(csvField(m.objectName(i)));
  for (int s = 0; s < tr.samples(); ++s) {
    for (int i = 0; i < n; ++i) {
      appendNumber(out, tr.time[s]);
      out += ',';
      out += names[i];
      for (const Trajectory::View& p : {tr.position(s), tr.velocity(s), tr.control(s)}) {
        for (int a = 0; a < 3; ++a) {
          out += ',';
          appendNumber(out, p(i, a));
        }
      }
      out += '\n';
    }
  }
  return out;
}

namespace {

// A limit the objects share, its value; where they differ, "per object"; where none, null.
json sharedLimit(const Eigen::VectorXd& limit) {
  if (!std::isfinite(limit.minCoeff())) {
    return std::isfinite(limit.maxCoeff()) ? json("per object") : json(nullptr);
  }
  return limit.minCoeff() == limit.maxCoeff() ? json(limit(0)) : json("per object");
}

json worstJson(const LimitsSummary::Worst& w, double step) {
  if (w.object.empty()) return nullptr;
  return {{"object", w.object},
          {"t", onStepGrid(w.t, step)},
          {"value", w.value},
          {"limit", w.limit},
          {"ratio", w.ratio()}};
}

json limitsJson(const Model& m, const LimitsSummary& ls) {
  if (!m.limited()) {
    return {{"max_speed", nullptr}, {"max_acceleration", nullptr}, {"held", true}};
  }
  json saturated = nullptr;
  if (ls.saturatedSteps > 0) {
    saturated = {{"steps", ls.saturatedSteps},
                 {"object_steps", ls.saturatedObjectSteps},
                 {"first", onStepGrid(ls.firstSaturated, m.step())},
                 {"last", onStepGrid(ls.lastSaturated, m.step())},
                 {"objects", ls.saturatedObjects},
                 {"object_count", ls.saturatedObjectCount},
                 {"liapunov_rose", ls.roseWhileSaturated},
                 {"max_rise", ls.maxRiseWhileSaturated}};
  }
  return {{"max_speed", sharedLimit(m.maxSpeed())},
          {"max_acceleration", sharedLimit(m.maxAcceleration())},
          {"held", ls.held},
          {"worst_speed", worstJson(ls.speed, m.step())},
          {"worst_acceleration", worstJson(ls.acceleration, m.step())},
          {"acceleration_limited_steps", ls.projected},
          {"saturated", saturated}};
}

}  // namespace

std::string reportJson(const Model& m, const Report& rep, const RunInfo& info,
                       const Validation* val) {
  // Times of the samples, which are on the step grid, as the grid reads.
  auto time = [&](std::optional<double> t) {
    return t ? json(onStepGrid(*t, m.step())) : json(nullptr);
  };
  json objects = json::array();
  auto limitOf = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (size_t i = 0; i < rep.objects.size(); ++i) {
    const ObjectResult& o = rep.objects[i];
    json stalled = nullptr;
    if (o.stalled) {
      stalled = {{"t", time(o.stalled->since)},
                 {"position", vec3(o.stalled->position)},
                 {"distance_to_target", o.stalled->distanceToTarget},
                 {"critical_point", o.stalled->saddle ? "saddle" : "local minimum"}};
    }
    objects.push_back(
        {{"name", o.name},
         {"arrived", o.arrived},
         {"stalled", stalled},
         {"final_position", vec3(o.finalPosition)},
         {"final_distance_to_target", o.finalDistanceToTarget},
         {"time_to_target", time(o.timeToTarget)},
         {"path_length", o.pathLength},
         {"path_ratio", o.pathRatio ? json(*o.pathRatio) : json(nullptr)},
         {"max_speed", o.maxSpeed},
         {"max_acceleration", o.maxControl},
         {"max_control", o.maxControl},
         {"min_clearance_solid",
          std::isfinite(o.minClearance) ? json(o.minClearance) : json(nullptr)},
         // The limits this object was given (its own, else the scenario's), beside
         // what it reached above: null where it has none.
         {"limits",
          {{"max_speed", limitOf(m.maxSpeed()(static_cast<int>(i)))},
           {"max_acceleration", limitOf(m.maxAcceleration()(static_cast<int>(i)))}}}});
  }
  const LiapunovSummary& l = rep.liapunov;
  json doc = {
      {"scenario", info.scenario},
      {"engine", info.engine},
      {"controller", toString(m.controller())},
      {"avoidance", toString(m.avoidance())},
      {"duration", m.duration()},
      {"step", m.step()},
      {"targets_avoided", m.targetsAvoided()},
      {"interaction_range", m.local() ? json(m.interactionRange()) : json(nullptr)},
      {"integrator", toString(m.integrator())},
      {"gyroscopic", m.gyroscopic()},
      {"integration",
       {{"steps", info.integration.steps},
        {"rejected_for_error", info.integration.rejectedForError},
        {"rejected_for_certificate", info.integration.rejectedForCertificate},
        {"smallest_step", info.integration.smallestStep},
        {"controller_evaluations", info.integration.evaluations}}},
      {"steps", rep.steps},
      {"reached", time(info.end)},
      {"trajectory", info.trajectory.empty() ? json(nullptr) : json(info.trajectory)},
      {"samples", info.samples},
      {"completed", info.failure.empty() && !info.interrupted},
      {"interrupted", info.interrupted},
      {"failure", info.failure.empty() ? json(nullptr) : json(info.failure)},
      {"failure_kind", info.failureKind.empty() ? json(nullptr) : json(info.failureKind)},
      {"failure_objects",
       info.failureKind.empty() ? json(nullptr) : json(info.failureObjects)},
      {"judge",
       info.judge.empty()
           ? json(nullptr)
           : json{{"engine", info.judge},
                  {"completed", info.judgeFailure.empty()},
                  {"failure", info.judgeFailure.empty() ? json(nullptr) : json(info.judgeFailure)},
                  {"failure_kind", info.judgeFailureKind.empty() ? json(nullptr)
                                                                 : json(info.judgeFailureKind)},
                  {"failure_objects", info.judgeFailureKind.empty()
                                          ? json(nullptr)
                                          : json(info.judgeFailureObjects)},
                  {"reached", time(info.judgeEnd)}}},
      {"all_arrived", rep.allArrived},
      {"makespan", time(rep.makespan)},
      {"flowtime", time(rep.flowtime)},
      {"limits", limitsJson(m, rep.limits)},
      {"stall_tolerance",
       {{"speed", rep.stallTolerance.speed},
        {"acceleration", rep.stallTolerance.acceleration},
        {"time", rep.stallTolerance.time}}},
      {"objects", objects},
      {"min_clearance",
       {{"point", clearanceJson(rep.pointClearance, m.step())},
        {"solid", clearanceJson(rep.solidClearance, m.step())},
        {"reach", rep.clearanceReach > 0.0 ? json(rep.clearanceReach) : json(nullptr)}}},
      {"liapunov",
       {{"initial", l.initial},
        {"final", l.final},
        {"monotone", l.monotone},
        {"max_increase", l.maxIncrease},
        {"max_increase_at", l.monotone ? json(nullptr) : time(l.maxIncreaseAt)},
        {"certificate_residual", l.certificateResidual},
        {"certificate_residual_at", l.certificateResidual > 0.0 ? time(l.certificateResidualAt) : json(nullptr)},
        {"suggested_step", l.suggestedStep > 0.0 ? json(l.suggestedStep) : json(nullptr)}}},
  };
  if (val != nullptr) {
    json contacts = json::array();
    for (const ContactEvent& c : val->contacts) {
      contacts.push_back({{"a", c.a},
                          {"b", c.b},
                          {"t_start", time(c.tStart)},
                          {"t_end", time(c.tEnd)},
                          {"max_depth", c.maxDepth},
                          {"where", {c.where(0), c.where(1), c.where(2)}}});
    }
    const StepBound& b = val->bound;
    doc["contacts"] = contacts;
    doc["collision_free"] = val->collisionFree();
    doc["bullet_min_clearance"] = clearanceJson(val->bulletMinClearance, m.step());
    doc["deviation_from_rk4"] = val->deviationFromRk4;
    doc["step_bound"] = {{"physics_step", b.physicsStep},
                         {"substeps_per_sample", b.substepsPerSample},
                         {"max_move_per_substep", b.maxMove},
                         {"limit", b.limit},
                         {"held", b.held},
                         {"chosen", b.automatic ? "automatic" : "given"},
                         {"speed_guarded_substeps", val->speedGuardedSubsteps}};
    doc["substeps"] = val->substeps;
    doc["bullet_controller_evaluations"] = val->evaluations;
  }
  return doc.dump(2) + "\n";
}

std::string sweepReportJson(const SweepSummary& s) {
  json vary = json::array();
  for (const auto& [name, values] : s.vary) vary.push_back({{"name", name}, {"values", values}});
  json doc = {{"scenario", s.scenario},
              {"fingerprint", s.fingerprint},
              {"identity",
               {{"scenario_content", s.contentHash},
                {"engine", s.engine},
                {"controller", s.controller},
                {"avoidance", s.avoidance},
                {"findpath", s.version}}},
              {"engine", s.engine},
              {"vary", vary},
              {"runs", s.runs},
              {"rows", s.rows},
              {"interrupted", s.interrupted}};
  if (!s.shard.empty()) doc["shard"] = s.shard;
  return doc.dump(2) + "\n";
}

std::optional<SweepSummary> readSweepReport(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    const json doc = json::parse(in);
    SweepSummary s;
    s.scenario = doc.at("scenario").get<std::string>();
    s.fingerprint = doc.at("fingerprint").get<std::string>();
    const json& id = doc.at("identity");
    s.contentHash = id.at("scenario_content").get<std::string>();
    s.engine = id.at("engine").get<std::string>();
    s.controller = id.at("controller").get<std::string>();
    s.avoidance = id.at("avoidance").get<std::string>();
    s.version = id.at("findpath").get<std::string>();
    for (const json& v : doc.at("vary"))
      s.vary.emplace_back(v.at("name").get<std::string>(),
                          v.at("values").get<std::vector<double>>());
    s.runs = doc.at("runs").get<long long>();
    s.rows = doc.at("rows").get<long long>();
    s.interrupted = doc.at("interrupted").get<bool>();
    if (doc.contains("shard")) s.shard = doc.at("shard").get<std::string>();
    return s;
  } catch (const json::exception& e) {
    // The library's own text names its exception's number, not what the reader needs.
    (void)e;
    throw OutputError(file.string() + ": is not the report of a findpath sweep");
  }
}

std::string viewerStateJson(const ViewerState& s) {
  json doc = {{"frames", s.frames},    {"seconds", s.seconds},  {"fps", s.fps},
              {"draw_fps", s.drawFps}, {"paused", s.paused},    {"restarts", s.restarts},
              {"speed", s.speed},      {"sim_time", s.simTime}, {"error", s.error},
              {"width", s.width},      {"height", s.height},    {"scene_width", s.sceneWidth}};
  if (s.running) {
    for (const ViewerState::Object& o : s.objects) {
      doc["objects"].push_back({{"name", o.name},
                                {"pixel", {o.pixelX, o.pixelY}},
                                {"visible", o.visible},
                                {"depth", o.depth},
                                {"convergence", o.convergence}});
    }
    doc["contacts"] = s.contacts;
  }
  if (s.picked) {
    const ViewerState::Picked& p = *s.picked;
    doc["picked"] = {{"name", p.name},
                     {"speed", p.speed},
                     {"distance_to_target", p.distanceToTarget},
                     {"convergence", p.convergence},
                     {"radius", p.radius},
                     {"mass", p.mass},
                     {"target_radius", p.targetRadius}};
  } else {
    doc["picked"] = nullptr;
  }
  doc["controls"] = json::array();
  for (const ViewerState::Control& c : s.controls)
    doc["controls"].push_back({{"label", c.label}, {"rect", {c.x0, c.y0, c.x1, c.y1}}});
  return doc.dump(2) + "\n";
}

}  // namespace findpath
