#include "findpath/core/run_data.hpp"

namespace findpath {

namespace {

// Objects of a refresh of the lists worth a thread: the controller's rows' grain, so that the
// lists keep the parts they were built in.
constexpr long long kListGrain = 1000;

std::unique_ptr<NeighbourLists> listsFor(const Model& m) {
  if (!(m.neighbourReach() > 0.0)) return nullptr;
  return std::make_unique<NeighbourLists>(m.neighbourReach(), m.neighbourSkin());
}

}  // namespace

RunData::RunData(const Model& model, ThreadPool* pool)
    : x(model.initialState().position),
      v(model.initialState().velocity),
      model_(model),
      pool_(pool),
      lists_(listsFor(model)),
      controller_(model, lists_.get(), pool) {}

void RunData::settle() {
  // The local L's rows, and gyroscopic steering, bring the lists to every state they evaluate.
  if (!lists_ || model_.local() || model_.gyroscopic() > 0.0) return;
  lists_->update(x, model_.objectRadius(), pool_, partsFor(pool_, x.rows(), kListGrain));
}

}  // namespace findpath
