#include "protocols/packing.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "io/error.hpp"
#include "io/json_reader.hpp"

namespace superdem {

namespace {

const char* names[] = {"compress", "relax", "hold", "done"};

double log_length(const Simulation& sim) { return std::log(sim.state().box.length.x()); }

}  // namespace

std::string PackingProtocol::phase_name() const { return names[static_cast<int>(phase_)]; }

void PackingProtocol::start(PackingPhase phase, const Simulation& sim) {
  phase_ = phase;
  phase_started_ = sim.state().time;
}

void PackingProtocol::choose_next_box(const Simulation& sim) {
  // A secant step on P_c(ln L) from the last two probes at rest, bounded by the stage strain;
  // without a usable slope (the first probes, or an unjammed one at P_c = 0), a fixed stage:
  // compress below the target, expand by a quarter stage above it.
  const double here = log_length(sim);
  const double target = settings_.target_pressure;
  double step = pressure_ < target ? -settings_.stage_strain : 0.25 * settings_.stage_strain;
  if (previous_ && pressure_ > 0.0 && previous_->second > 0.0 && previous_->first != here) {
    const double slope = (pressure_ - previous_->second) / (here - previous_->first);  // < 0: compressing raises P
    if (slope < 0.0) step = std::clamp((target - pressure_) / slope, -settings_.stage_strain, settings_.stage_strain);
  }
  previous_ = std::make_pair(here, pressure_);
  target_log_length_ = here + step;
  target_set_ = true;
  ++probes_;
}

bool PackingProtocol::advance(Simulation& sim) {
  if (phase_ == PackingPhase::done) return true;
  const double dt = sim.settings().dt;
  if (phase_ == PackingPhase::compress && !target_set_) {
    target_log_length_ = log_length(sim) - settings_.stage_strain;
    target_set_ = true;
  }
  sim.mutable_settings().drag_time = phase_ == PackingPhase::hold ? 0.0 : settings_.drag_time;
  for (std::int64_t k = 0; k < settings_.measure_every; ++k) {
    if (phase_ == PackingPhase::compress) {
      const double gap = target_log_length_ - log_length(sim);
      const double move = std::clamp(gap, -settings_.compression_rate * dt, settings_.compression_rate * dt);
      if (move != 0.0) sim.scale_box(Vec3::Constant(std::exp(move)));
    }
    sim.step(k + 1 == settings_.measure_every);
  }
  const ContactTotals& totals = sim.last_totals();
  pressure_ = totals.virial.trace() / (3.0 * sim.state().box.volume()) / sim.settings().contact.kn;
  const double kinetic = kinetic_energy(sim.state().bodies, sim.state().shapes).total();
  const double elapsed = sim.state().time - phase_started_;
  if (sim.state().time > settings_.max_time)
    throw Error("/protocol/max_time", fmt::format("no stable packing after t = {} (phase {}, P = {:.3g}, {} probes)",
                                                  sim.state().time, phase_name(), pressure_, probes_));
  const double target = settings_.target_pressure;
  const bool in_tolerance = std::abs(pressure_ / target - 1.0) <= settings_.tolerance;
  switch (phase_) {
    case PackingPhase::compress:
      if (std::abs(target_log_length_ - log_length(sim)) < 1e-12) {
        // Far below the target (a gas), no probe is worth a relaxation: keep compressing.
        if (probes_ == 0 && pressure_ < 0.1 * target) {
          target_log_length_ -= settings_.stage_strain;
        } else {
          start(PackingPhase::relax, sim);
        }
      }
      break;
    case PackingPhase::relax:
      if (kinetic <= settings_.quiet_fraction * totals.elastic_energy || elapsed >= settings_.relax_time) {
        if (in_tolerance && totals.elastic_energy > 0.0) {
          start(PackingPhase::hold, sim);
        } else {
          choose_next_box(sim);
          start(PackingPhase::compress, sim);
        }
      }
      break;
    case PackingPhase::hold:
      if (elapsed >= settings_.hold_time) {
        if (judge(sim)) {
          phase_ = PackingPhase::done;
        } else {
          choose_next_box(sim);
          start(PackingPhase::compress, sim);
        }
      }
      break;
    case PackingPhase::done:
      break;
  }
  return phase_ == PackingPhase::done;
}

bool PackingProtocol::judge(const Simulation& sim) {
  const Observation o = sim.observe();
  const std::vector<ContactRecord> contacts = sim.contacts();
  double mean_normal = 0.0;
  for (const ContactRecord& c : contacts) mean_normal += std::abs(c.normal_force);
  mean_normal = contacts.empty() ? 0.0 : mean_normal / contacts.size();
  double worst_force = 0.0;
  for (const Vec3& f : sim.state().bodies.force) worst_force = std::max(worst_force, f.norm());
  const double kinetic_ratio = o.elastic_energy > 0 ? o.kinetic.total() / o.elastic_energy : INFINITY;
  const double force_ratio = mean_normal > 0 ? worst_force / mean_normal : INFINITY;
  audit_ = {{"time", sim.state().time},
            {"pressure", o.pressure / sim.settings().contact.kn},
            {"contact_pressure", pressure_},
            {"kinetic_over_elastic", kinetic_ratio},
            {"max_net_force_over_mean_contact_force", force_ratio},
            {"probes", probes_},
            {"criteria",
             {{"target_pressure", settings_.target_pressure},
              {"tolerance", settings_.tolerance},
              {"kinetic_fraction", settings_.kinetic_fraction},
              {"force_fraction", settings_.force_fraction},
              {"hold_time_drag_off", settings_.hold_time}}}};
  return std::abs(pressure_ / settings_.target_pressure - 1.0) <= settings_.tolerance &&
         kinetic_ratio <= settings_.kinetic_fraction && force_ratio <= settings_.force_fraction;
}

nlohmann::json PackingProtocol::state_json() const {
  nlohmann::json j = {{"type", "packing"},         {"phase", phase_name()},    {"pressure", pressure_},
                      {"phase_started", phase_started_}, {"target_log_length", target_log_length_},
                      {"target_set", target_set_}, {"probes", probes_},        {"audit", audit_}};
  j["previous"] = previous_ ? nlohmann::json({previous_->first, previous_->second}) : nlohmann::json(nullptr);
  return j;
}

void PackingProtocol::restore(const nlohmann::json& state) {
  try {
    const std::string phase = state.at("phase").get<std::string>();
    const auto it = std::find(std::begin(names), std::end(names), phase);
    if (it == std::end(names)) throw Error("protocol", "unknown phase \"" + phase + "\"");
    phase_ = static_cast<PackingPhase>(it - std::begin(names));
    pressure_ = state.at("pressure").get<double>();
    phase_started_ = state.at("phase_started").get<double>();
    target_log_length_ = state.at("target_log_length").get<double>();
    target_set_ = state.at("target_set").get<bool>();
    probes_ = state.at("probes").get<std::int64_t>();
    audit_ = state.at("audit");
    const nlohmann::json& previous = state.at("previous");
    previous_ = previous.is_null() ? std::nullopt
                                   : std::optional(std::make_pair(previous[0].get<double>(), previous[1].get<double>()));
  } catch (const nlohmann::json::exception& e) {
    throw Error("protocol", std::string("the checkpoint's protocol state is damaged: ") + e.what());
  }
}

PackingSettings read_packing_settings(const nlohmann::json& object, const std::string& path) {
  const JsonReader r(object, path);
  PackingSettings s;
  r.choice_or("type", "packing", {"packing"});
  s.target_pressure = r.number_or("target_pressure", s.target_pressure, 1e-12, 1.0);
  s.tolerance = r.number_or("tolerance", s.tolerance, 1e-6, 1.0);
  s.compression_rate = r.number_or("compression_rate", s.compression_rate, 1e-9, 10.0);
  s.stage_strain = r.number_or("stage_strain", s.stage_strain, 1e-9, 1.0);
  s.drag_time = r.number_or("drag_time", s.drag_time, 1e-6, 1e9);
  s.relax_time = r.number_or("relax_time", s.relax_time, 0.0, 1e9);
  s.quiet_fraction = r.number_or("quiet_fraction", s.quiet_fraction, 0.0, 1e9);
  s.hold_time = r.number_or("hold_time", s.hold_time, 0.0, 1e9);
  s.kinetic_fraction = r.number_or("kinetic_fraction", s.kinetic_fraction, 0.0, 1e9);
  s.force_fraction = r.number_or("force_fraction", s.force_fraction, 0.0, 1e9);
  s.measure_every = r.integer_or("measure_every", s.measure_every, 1, 1'000'000);
  s.max_time = r.number_or("max_time", s.max_time, 0.0, 1e12);
  r.finish();
  return s;
}

}  // namespace superdem
