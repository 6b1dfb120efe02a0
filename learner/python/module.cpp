// copo_sdp._core: the C++ side of the Python package (learner/python/copo_sdp). A Scene with
// the step results as numpy arrays, the VectorEnv, trained populations, and the references the
// tests compare against. The Python package builds the PettingZoo-style API on top.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>

#include "actor/experiment_config.h"
#include "actor/neighbourhood_reward.h"
#include "actor/policy_driver.h"
#include "common/config/config_error.h"
#include "common/rl/gaussian_policy.h"
#include "learner/policy_export.h"
#include "sim/reference_actions.h"
#include "sim/render/top_down_renderer.h"
#include "sim/scene.h"
#include "vector_env.h"

namespace py = pybind11;
using namespace copo;

namespace {

template <typename T>
py::array_t<T> array(std::vector<size_t> shape) {
  return py::array_t<T>(shape);
}

sim::SceneConfig scene_config(const std::string& name, const std::vector<std::string>& settings) {
  sim::SceneConfig c;
  c.scene = name;
  for (const std::string& kv : settings) sim::apply_scene_override(c, kv);
  return sim::resolve_scene_config(c);
}

// One step result as a dict of arrays, one row per reported agent (spawn order).
py::dict result_dict(const sim::StepResult& r) {
  const size_t n = r.agents.size(), d = static_cast<size_t>(r.obs_dim);
  auto ids = array<int32_t>({n});
  auto obs = array<float>({n, d});
  auto reward = array<float>({n});
  auto done = array<bool>({n});
  auto spawned = array<bool>({n});
  auto term = array<int8_t>({n});
  auto pose = array<double>({n, 5});  // x, y, heading, speed km/h, route progress
  auto on_route = array<bool>({n});
  auto road = array<int32_t>({n});        // the road located on (Scene.road_names), -1 off lanes
  auto route_road = array<int32_t>({n});  // the route's current road
  for (size_t i = 0; i < n; ++i) {
    const sim::AgentStep& a = r.agents[i];
    ids.mutable_at(i) = a.id;
    std::memcpy(obs.mutable_data(i, 0), a.obs, d * sizeof(float));
    reward.mutable_at(i) = a.reward;
    done.mutable_at(i) = a.done;
    spawned.mutable_at(i) = a.spawned;
    term.mutable_at(i) = static_cast<int8_t>(a.info.termination);
    const double p[5] = {a.info.x, a.info.y, a.info.heading, a.info.speed_kmh,
                         a.info.route_progress};
    for (int k = 0; k < 5; ++k) pose.mutable_at(i, k) = p[k];
    on_route.mutable_at(i) = a.info.on_route;
    road.mutable_at(i) = a.info.road;
    route_road.mutable_at(i) = a.info.route_road;
  }
  py::dict out;
  out["ids"] = ids;
  out["obs"] = obs;
  out["reward"] = reward;
  out["done"] = done;
  out["spawned"] = spawned;
  out["termination"] = term;
  out["pose"] = pose;
  out["on_route"] = on_route;
  out["road"] = road;
  out["route_road"] = route_road;
  out["episode_step"] = r.episode_step;
  out["episode_done"] = r.episode_done;
  return out;
}

class PyScene {
 public:
  PyScene(const std::string& name, const std::vector<std::string>& settings)
      : scene_(std::make_unique<sim::Scene>(scene_config(name, settings))) {}
  explicit PyScene(const sim::SceneConfig& config) : scene_(std::make_unique<sim::Scene>(config)) {}
  py::dict reset(uint64_t seed) { return result_dict(scene_->reset(seed)); }
  py::dict step(py::array_t<int32_t, py::array::c_style | py::array::forcecast> ids,
                py::array_t<float, py::array::c_style | py::array::forcecast> actions) {
    if (actions.ndim() != 2 || actions.shape(1) != 2 || actions.shape(0) != ids.size())
      throw std::invalid_argument("step: actions must be [len(ids), 2]");
    actions_.clear();
    for (py::ssize_t i = 0; i < ids.size(); ++i)
      actions_.push_back({ids.at(i), {actions.at(i, 0), actions.at(i, 1)}});
    const sim::StepResult* r;
    {
      py::gil_scoped_release release;
      r = &scene_->step(actions_);
    }
    return result_dict(*r);
  }
  // Neighbourhood and global rewards of the last result, one per row (0 for spawned rows).
  py::tuple team_rewards(double radius) {
    const sim::StepResult& r = scene_->last();
    learner::neighbourhood_rewards(r, radius, learner::NeighbourhoodRule::kActed, r_n_, cand_);
    const size_t n = r.agents.size();
    auto nb = array<float>({n});
    auto gl = array<float>({n});
    const double g = learner::global_reward(r);
    for (size_t i = 0, k = 0; i < n; ++i) {
      const bool s = r.agents[i].spawned;
      nb.mutable_at(i) = s ? 0.0f : r_n_[k];
      gl.mutable_at(i) = s ? 0.0f : static_cast<float>(g);
      k += !s;
    }
    return py::make_tuple(nb, gl);
  }
  std::vector<int> agents_within(int id, double radius) const {
    std::vector<sim::AgentId> out;
    scene_->agents_within(id, radius, out);
    return {out.begin(), out.end()};
  }
  py::array_t<uint8_t> render(int width) const {
    render::RenderOptions opt;
    if (width > 0) opt.width_px = width;
    const render::RgbImage img = render::render_scene_rgb(*scene_, opt);
    auto out = array<uint8_t>(
        {static_cast<size_t>(img.height), static_cast<size_t>(img.width), size_t{3}});
    std::memcpy(out.mutable_data(), img.pixels.data(), img.pixels.size());
    return out;
  }
  const sim::Scene& scene() const { return *scene_; }

 private:
  std::unique_ptr<sim::Scene> scene_;
  std::vector<sim::AgentAction> actions_;
  std::vector<float> r_n_;
  std::vector<const sim::AgentStep*> cand_;
};

// A view of one of the VectorEnv's buffers as a numpy array, kept alive by the env.
template <typename T>
py::array_t<T> view(py::object owner, std::vector<T>& v, std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape, v.data(), owner);
}

class PyPolicy {
 public:
  PyPolicy(const std::string& path, const std::vector<std::string>& settings)
      : p_(learner::load_trained_policy(path, settings)) {
    obs_dim_ = p_.policy.input_size() - (p_.config.uses_lcf() ? 1 : 0);
  }
  const learner::TrainedPolicy& trained() const { return p_; }
  int obs_dim() const { return obs_dim_; }
  // Batched actions for rows of observations; `lcf` holds each row's u in [-1, 1] when the
  // algorithm has an LCF (drawn from the learned distribution when empty).
  py::array_t<float> act(py::array_t<float, py::array::c_style | py::array::forcecast> obs,
                         py::object lcf, bool deterministic, uint64_t seed) {
    if (obs.ndim() != 2 || obs.shape(1) != obs_dim_)
      throw std::invalid_argument("act: observations must be [n, " + std::to_string(obs_dim_) +
                                  "]");
    const int n = static_cast<int>(obs.shape(0));
    const bool with_lcf = p_.config.uses_lcf();
    learner::Mat<float> x(obs_dim_ + (with_lcf ? 1 : 0), n);
    Rng rng(seed);
    std::vector<double> u(n, 0.0);
    if (with_lcf) {
      if (lcf.is_none()) {
        for (int i = 0; i < n; ++i) u[i] = p_.lcf.sample(rng);
      } else {
        auto given = lcf.cast<py::array_t<double, py::array::forcecast>>();
        if (given.size() != n) throw std::invalid_argument("act: lcf needs one value per row");
        for (int i = 0; i < n; ++i) u[i] = given.at(i);
      }
    }
    for (int i = 0; i < n; ++i) {
      std::memcpy(x.col(i).data(), obs.data(i, 0), obs_dim_ * sizeof(float));
      if (with_lcf) x(obs_dim_, i) = static_cast<float>(learner::LcfDistribution::feature(u[i]));
    }
    auto out = array<float>({static_cast<size_t>(n), size_t{2}});
    {
      py::gil_scoped_release release;
      nn::Mlp<float>::Workspace ws;
      const auto y = p_.policy.infer(x, ws);
      for (int i = 0; i < n; ++i) {
        float a[2];
        if (deterministic) {
          a[0] = y(0, i);
          a[1] = y(1, i);
        } else {
          learner::sample_gaussian<float>(y.col(i), 2, rng, a);
        }
        out.mutable_at(i, 0) = a[0];
        out.mutable_at(i, 1) = a[1];
      }
    }
    return out;
  }

 private:
  learner::TrainedPolicy p_;
  int obs_dim_ = 0;
};

// Evaluation's driver of a population in one scene: LCF draws at spawn, stochastic actions, from
// its own random stream (copo_eval's episode loop, step by step).
class PyDriver {
 public:
  PyDriver(const PyPolicy& p, uint64_t rng_seed)
      : rng_(rng_seed),
        driver_(p.trained().config, p.trained().policy, p.trained().lcf, p.obs_dim(), rng_) {}
  // Adopts the scene's newcomers and returns (ids, actions) for its alive agents.
  py::tuple act(const PyScene& s) {
    driver_.adopt(s.scene().last());
    driver_.act(s.scene().last(), actions_);
    const size_t n = actions_.size();
    auto ids = array<int32_t>({n});
    auto acts = array<float>({n, size_t{2}});
    for (size_t i = 0; i < n; ++i) {
      ids.mutable_at(i) = actions_[i].id;
      acts.mutable_at(i, 0) = actions_[i].action.steering;
      acts.mutable_at(i, 1) = actions_[i].action.throttle;
    }
    return py::make_tuple(ids, acts);
  }

 private:
  Rng rng_;
  learner::PolicyDriver driver_;
  std::vector<sim::AgentAction> actions_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of copo_sdp: scenes, vectorised scenes and trained populations";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.def("scene_names", &sim::scene_names);
  m.def("termination_names", [] {
    std::vector<std::string> v;
    for (int t = 0; t < 5; ++t)
      v.push_back(sim::termination_name(static_cast<sim::Termination>(t)));
    return v;
  });

  py::class_<PyScene>(m, "Scene")
      .def(py::init<const std::string&, const std::vector<std::string>&>(), py::arg("name"),
           py::arg("settings") = std::vector<std::string>{})
      .def("reset", &PyScene::reset, py::arg("seed"))
      .def("step", &PyScene::step, py::arg("ids"), py::arg("actions"))
      .def("team_rewards", &PyScene::team_rewards, py::arg("radius") = 10.0)
      .def("agents_within", &PyScene::agents_within, py::arg("id"), py::arg("radius"))
      .def("render", &PyScene::render, py::arg("width") = 0)
      .def_property_readonly("obs_dim", [](const PyScene& s) { return s.scene().obs_dim(); })
      .def_property_readonly("num_agents",
                             [](const PyScene& s) { return s.scene().config().num_agents; })
      .def_property_readonly("horizon", [](const PyScene& s) { return s.scene().config().horizon; })
      .def_property_readonly("name", [](const PyScene& s) { return s.scene().config().scene; })
      .def_property_readonly("road_names",
                             [](const PyScene& s) {
                               std::vector<std::string> names;
                               for (const sim::Road& r : s.scene().network().roads())
                                 names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("upstream_slots",
                             [](const PyScene& s) {
                               int n = 0;
                               for (const auto& slot : s.scene().network().spawn_slots())
                                 n += slot.index == 0;
                               return n;
                             })
      .def_property_readonly("episode_done",
                             [](const PyScene& s) { return s.scene().episode_done(); });

  py::class_<python::VectorEnv>(m, "VectorEnv")
      .def(py::init([](const std::string& name, int num_envs,
                       const std::vector<std::string>& settings, int threads, double radius) {
             return std::make_unique<python::VectorEnv>(scene_config(name, settings), num_envs,
                                                        threads, radius);
           }),
           py::arg("name"), py::arg("num_envs"), py::arg("settings") = std::vector<std::string>{},
           py::arg("threads") = 1, py::arg("neighbourhood_radius") = 10.0)
      .def("reset", &python::VectorEnv::reset, py::arg("seeds"))
      .def(
          "step",
          [](python::VectorEnv& v,
             py::array_t<float, py::array::c_style | py::array::forcecast> actions) {
            if (actions.ndim() != 3 || actions.shape(0) != v.num_envs() ||
                actions.shape(1) != v.max_agents() || actions.shape(2) != 2)
              throw std::invalid_argument("step: actions must be [num_envs, max_agents, 2]");
            py::gil_scoped_release release;
            v.step(actions.data());
          },
          py::arg("actions"))
      .def(
          "agents_within",
          [](const python::VectorEnv& v, int env, int id, double radius) {
            if (env < 0 || env >= v.num_envs())
              throw std::invalid_argument("no scene " + std::to_string(env));
            std::vector<sim::AgentId> out;
            v.scene(env).agents_within(id, radius, out);
            return std::vector<int>(out.begin(), out.end());
          },
          py::arg("env"), py::arg("id"), py::arg("radius"))
      .def_property_readonly("num_envs", &python::VectorEnv::num_envs)
      .def_property_readonly("max_agents", &python::VectorEnv::max_agents)
      .def_property_readonly("obs_dim", &python::VectorEnv::obs_dim)
      .def("arrays", [](py::object self) {
        auto& v = self.cast<python::VectorEnv&>();
        const py::ssize_t e = v.num_envs(), a = v.max_agents(), d = v.obs_dim();
        py::dict out;
        out["obs"] = view(self, v.obs, {e, a, d});
        out["alive"] = view(self, v.alive, {e, a});
        out["valid"] = view(self, v.valid, {e, a});
        out["ids"] = view(self, v.ids, {e, a});
        out["rewards"] = view(self, v.rewards, {e, a});
        out["neighbourhood_rewards"] = view(self, v.neighbourhood, {e, a});
        out["global_rewards"] = view(self, v.global, {e, a});
        out["terminated"] = view(self, v.terminated, {e, a});
        out["truncated"] = view(self, v.truncated, {e, a});
        out["termination"] = view(self, v.termination, {e, a});
        out["spawned"] = view(self, v.spawned, {e, a});
        out["episode_reset"] = view(self, v.episode_reset, {e});
        out["episode_seed"] = view(self, v.episode_seed, {e});
        return out;
      });

  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&, const std::vector<std::string>&>(), py::arg("path"),
           py::arg("settings") = std::vector<std::string>{})
      .def("act", &PyPolicy::act, py::arg("observations"), py::arg("lcf") = py::none(),
           py::arg("deterministic") = false, py::arg("seed") = 0)
      .def_property_readonly("obs_dim", &PyPolicy::obs_dim)
      .def_property_readonly("scene",
                             [](const PyPolicy& p) { return p.trained().config.scene.scene; })
      .def_property_readonly("num_agents",
                             [](const PyPolicy& p) { return p.trained().config.scene.num_agents; })
      .def_property_readonly(
          "algorithm",
          [](const PyPolicy& p) { return learner::algorithm_name(p.trained().config.algorithm); })
      .def_property_readonly("uses_lcf",
                             [](const PyPolicy& p) { return p.trained().config.uses_lcf(); })
      .def_property_readonly("lcf_mean_deg",
                             [](const PyPolicy& p) { return p.trained().lcf.mean_degrees(); })
      .def_property_readonly("lcf_std_deg",
                             [](const PyPolicy& p) { return p.trained().lcf.stddev_degrees(); })
      .def_property_readonly("env_steps", [](const PyPolicy& p) { return p.trained().env_steps; })
      .def_property_readonly("config_text", [](const PyPolicy& p) {
        return learner::experiment_text(learner::to_proto(p.trained().config));
      });

  // The scene a population was trained in (its whole scene section), with scene settings applied.
  m.def(
      "policy_scene",
      [](const PyPolicy& p, const std::vector<std::string>& settings) {
        sim::SceneConfig c = p.trained().config.scene;
        for (const std::string& kv : settings) sim::apply_scene_override(c, kv);
        return std::make_unique<PyScene>(sim::resolve_scene_config(c));
      },
      py::arg("policy"), py::arg("settings") = std::vector<std::string>{});

  py::class_<PyDriver>(m, "PopulationDriver")
      .def(py::init<const PyPolicy&, uint64_t>(), py::arg("policy"), py::arg("rng_seed"),
           py::keep_alive<1, 2>())
      .def("act", &PyDriver::act, py::arg("scene"));

  // The C++ references of the tests: a scene stepped with the reference actions (every agent's
  // sinusoid) for `steps` steps, every reported row's observation and reward in order.
  m.def(
      "reference_rollout",
      [](const std::string& name, const std::vector<std::string>& settings, uint64_t seed,
         int steps) {
        sim::Scene scene(scene_config(name, settings));
        std::vector<float> obs, rewards;
        const sim::StepResult* r = &scene.reset(seed);
        auto keep = [&](const sim::StepResult& res) {
          for (const auto& a : res.agents) {
            obs.insert(obs.end(), a.obs, a.obs + res.obs_dim);
            rewards.push_back(a.reward);
          }
        };
        keep(*r);
        std::vector<sim::AgentAction> actions;
        for (int t = 0; t < steps && !r->episode_done; ++t) {
          actions.clear();
          for (const auto& a : r->agents)
            if (!a.done) actions.push_back({a.id, sim::sinusoid_action(a.id, t)});
          r = &scene.step(actions);
          keep(*r);
        }
        auto o = array<float>({rewards.size(), static_cast<size_t>(scene.obs_dim())});
        std::memcpy(o.mutable_data(), obs.data(), obs.size() * sizeof(float));
        auto rw = array<float>({rewards.size()});
        std::memcpy(rw.mutable_data(), rewards.data(), rewards.size() * sizeof(float));
        return py::make_tuple(o, rw);
      },
      py::arg("name"), py::arg("settings"), py::arg("seed"), py::arg("steps"));
  m.def("reference_action", [](int id, int t) {
    const sim::Action a = sim::sinusoid_action(id, t);
    return py::make_tuple(a.steering, a.throttle);
  });
}
