#include "core/sim/observer_monitor_block.h"

namespace roverhm {

namespace {
RoverAgentConfig FaultFree(RoverAgentConfig c) {
  c.faults.clear();  // the observer is fault-free by definition
  return c;
}
}  // namespace

ObserverMonitorBlock::ObserverMonitorBlock(std::shared_ptr<const RoverModel> model, const MissionSpec& mission,
                                           RoverAgentConfig config, int offset,
                                           const std::optional<HealthMonitorParams>& monitor,
                                           const std::optional<SoilEstimatorParams>& soil)
    : mission_(mission), observer_(std::move(model), mission, FaultFree(std::move(config)), offset) {
  if (soil) {
    soil_.emplace(*soil, observer_.model().parameters(), observer_.model().NominalSoil());
    soil_->Initialise(soil_data_);
  }
  size_ = RoverState::kSize;
  if (monitor) {
    monitor_.emplace(*monitor);
    const int m = monitor_->StateSize();
    size_ += m;
    monitor_jacobian_ = Eigen::MatrixXd::Zero(m, m);
    monitor_->CalcJacobian(monitor_jacobian_);
    monitor_rate_before_ = monitor_jump_ = Eigen::VectorXd::Zero(m);
  }
}

void ObserverMonitorBlock::InitialiseState(Eigen::Ref<Eigen::VectorXd> x_full, RoverWorkspace& ws) const {
  observer_.InitialiseState(x_full, ws);
}

void ObserverMonitorBlock::RestartObserverAt(const Waypoint& start, double heading_rad,
                                             Eigen::Ref<Eigen::VectorXd> x_full, RoverWorkspace& ws) {
  MissionSpec from = mission_;
  from.start = start;
  from.start_heading_rad = heading_rad;
  observer_ = RoverAgent(observer_.shared_model(), from, observer_.config(), observer_.offset());
  observer_.InitialiseState(x_full, ws);
}

void ObserverMonitorBlock::CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                           Eigen::Ref<Eigen::VectorXd> xdot_full, RoverWorkspace& ws) const {
  observer_.CalcDerivatives(x_full, xdot_full, ws);
  if (!monitor_) return;
  const int o = monitor_offset(), m = monitor_->StateSize();
  monitor_->CalcDerivatives(monitor_data_, x_full.segment(o, m), xdot_full.segment(o, m));
}

void ObserverMonitorBlock::CalcJacobian(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                        Eigen::Ref<Eigen::MatrixXd> J_full, RoverWorkspace& ws) const {
  observer_.CalcJacobian(x_full, J_full, ws);
  if (!monitor_) return;
  const int o = monitor_offset(), m = monitor_->StateSize();
  J_full.block(o, o, m, m) = monitor_jacobian_;
}

void ObserverMonitorBlock::AppendJacobianPattern(std::vector<Eigen::Triplet<double>>& pattern) const {
  const auto rover = RoverModel::JacobianPattern(offset());
  pattern.insert(pattern.end(), rover.begin(), rover.end());
  if (monitor_) monitor_->AppendJacobianTriplets(monitor_offset(), pattern);
}

void ObserverMonitorBlock::CalcRoots(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                     Eigen::Ref<Eigen::VectorXd> g) const {
  observer_.model().CalcRoots(x_full.segment<RoverState::kSize>(offset()), g.head<RoverModel::kRootCount>());
}

void ObserverMonitorBlock::AppendStateNames(std::vector<std::string>& names) const {
  for (const std::string& n : RoverState::StateNames("observer.")) names.push_back(n);
  if (monitor_)
    for (const std::string& n : monitor_->StateNames()) names.push_back("monitor." + n);
}

void ObserverMonitorBlock::AppendAbsoluteTolerances(double scale, std::vector<double>& atol) const {
  const std::vector<double> rover = RoverState::AbsoluteTolerances(scale);
  atol.insert(atol.end(), rover.begin(), rover.end());
  atol.resize(atol.size() + static_cast<size_t>(size_ - RoverState::kSize), scale);
}

const AgentSample& ObserverMonitorBlock::SampleObserver(long k, double t,
                                                        const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                                        RoverWorkspace& ws, const RoverInputs* forced,
                                                        int follow_target_index) {
  return observer_.OnSample(k, t, x_full, ws, forced, follow_target_index);
}

MonitoredSignals ObserverMonitorBlock::ObserverSignals() const {
  return MonitoredSignalsOf(observer_.last_sample(), observer_.inputs());
}

void ObserverMonitorBlock::SampleMonitor(long k, double t, Eigen::Ref<Eigen::VectorXd> x_full,
                                         const MonitoredSignals& real, RoverWorkspace& ws, bool restart) {
  if (monitor_) {
    MonitorInputs in = MakeMonitorInputs(real, ObserverSignals());
    // The ground under the rover as the observer's map shows it (docs/model.md §7.8), at the
    // observer's own position: the map it drives on, never the real rover's terrain.
    const AgentSample& o = observer_.last_sample();
    in.map = CalcMapFeatures(observer_.model().terrain(), o.truth.x_m, o.truth.y_m,
                             monitor_->params().terrain);
    auto xm = x_full.segment(monitor_offset(), monitor_->StateSize());
    monitor_->CalcDerivatives(monitor_data_, xm, monitor_rate_before_);
    if (restart) {  // as Step at k = 0 (the driver restarts the integrator: x changed)
      monitor_->Reset(monitor_data_);
      monitor_->CalcInitialState(in, xm);
    }
    monitor_sample_ = monitor_->Step(monitor_data_, k, t, xm, in);
    monitor_inputs_ = in;
    monitor_->CalcDerivatives(monitor_data_, xm, monitor_jump_);
    monitor_jump_ -= monitor_rate_before_;
  }
  if (soil_) {
    if (k == 0) soil_->Initialise(soil_data_);
    SoilSample s;
    s.sample_period_s = observer_.config().sample_period_s;
    s.real = &real.measurement;
    s.observer = &observer_.last_outputs();
    soil_->Update(soil_data_, s);
    observer_.SetSoil(soil_data_.Soil(), x_full, ws);
  }
}

void ObserverMonitorBlock::HoldMonitor() {
  if (monitor_) monitor_jump_.setZero();
}

void ObserverMonitorBlock::CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump_full) const {
  observer_.CalcHeldInputJump(jump_full);
  if (monitor_) jump_full.segment(monitor_offset(), monitor_->StateSize()) = monitor_jump_;
}

double ObserverMonitorBlock::SignalValue(Signal signal, int wheel, bool real_complete) const {
  return ObserverOrMonitorSignalValue(signal, wheel, observer_.last_sample(), observer_.inputs(), observer_.soil(),
                                      monitor_sample_,
                                      monitor_inputs_, real_complete);
}

}  // namespace roverhm
