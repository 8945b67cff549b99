#pragma once
/// @file
/// The sim-only topics (idl/graspd.idl, module sim) on one participant: what a benchmark and
/// graspd-mockrobot --serve both open, each with its own readers and writers on them.

#include "graspd/common/dds.hpp"
#include "graspd/common/topics.hpp"
#include "graspd/common/wire.hpp"

namespace graspd::dds {

struct SimTopics {
  explicit SimTopics(const Participant& p)
      : command(p, topics::kSceneCommand),
        state(p, topics::kSceneState),
        execute(p, topics::kExecuteGrasp),
        result(p, topics::kExecutionResult) {}
  Topic<graspd_v1_sim_SceneCommand> command;
  Topic<graspd_v1_sim_SceneState> state;
  Topic<graspd_v1_sim_ExecuteGrasp> execute;
  Topic<graspd_v1_sim_ExecutionResult> result;
};

}  // namespace graspd::dds
