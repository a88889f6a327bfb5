#include "findpath/core/data.hpp"

#include <utility>

#include "stages.hpp"

namespace findpath {

namespace {

// Objects of a refresh of the lists worth a thread: the controller's rows' grain, so that the
// lists keep the parts they were built in.
constexpr long long kListGrain = 1000;

std::unique_ptr<NeighbourLists> listsFor(const Model& m, const NeighbourLists* copy) {
  if (!(m.neighbourReach() > 0.0)) return nullptr;
  if (copy != nullptr) return std::make_unique<NeighbourLists>(*copy);
  return std::make_unique<NeighbourLists>(m.neighbourReach(), m.neighbourSkin());
}

}  // namespace

Data::Workspace::Workspace(const Model& model, ThreadPool* pool, const NeighbourLists* copy)
    : lists(listsFor(model, copy)), controller(model, lists.get(), pool) {}

Data::Workspace::~Workspace() = default;

Data::Data(const Model& model, ThreadPool* pool)
    : x(model.initialState().position),
      v(model.initialState().velocity),
      model_(&model),
      pool_(pool),
      ws_(std::make_unique<Workspace>(model, pool, nullptr)) {}

Data::~Data() = default;

Data::Data(const Data& o)
    : t(o.t),
      x(o.x),
      v(o.v),
      u(o.u),
      now(o.now),
      stepping(o.stepping),
      model_(o.model_),
      pool_(o.pool_),
      ws_(std::make_unique<Workspace>(*o.model_, o.pool_, o.ws_->lists.get())),
      evaluations_(o.evaluations_) {}

Data& Data::operator=(const Data& o) {
  if (this != &o) {
    Data copy(o);
    *this = std::move(copy);
  }
  return *this;
}

Data::Data(Data&&) noexcept = default;
Data& Data::operator=(Data&&) noexcept = default;

void Data::setPool(ThreadPool* pool) {
  if (pool == pool_) return;
  pool_ = pool;
  ws_ = std::make_unique<Workspace>(*model_, pool, ws_->lists.get());
}

StageBuffers& Data::stages() {
  if (!ws_->stages) ws_->stages = std::make_unique<StageBuffers>(model_->objectCount());
  return *ws_->stages;
}

void Data::settle() {
  // The local L's rows, and gyroscopic steering, bring the lists to every state they evaluate.
  const Model& m = *model_;
  if (!ws_->lists || m.local() || m.gyroscopic() > 0.0) return;
  ws_->lists->update(x, m.objectRadius(), pool_, partsFor(pool_, x.rows(), kListGrain));
}

}  // namespace findpath
