#pragma once
// The DDP transcription of the formulation: the paper's penalty form as action models.
#include "ocp/ddp.hpp"
#include "ocp/formulation.hpp"

namespace ocp {

/// A running node: dynamics eq. 16; cost ℓ_x + ℓ_f + ℓ_r + the penalties ℓ_K (friction pyramid and
/// f_z bounds), ℓ_kin (kinematic limit) and ℓ_h (height bound), or, with multipliers set (the constrained DDP), the same
/// rows' augmented-Lagrangian terms ψ in place of the penalties.
class CentroidalRunningModel final : public ActionModel {
 public:
  explicit CentroidalRunningModel(const CentroidalFormulation& f) : f_(f) {}
  void setNode(const NodeSpec& node) { node_ = node; }
  /// The multipliers, penalties and caps of the augmented terms (pointers kept, not owned); nullptr: penalties.
  void setMultipliers(const NodeMultipliers* m, const AlPenalty* rho, const AlPenalty* cap) {
    multipliers_ = m, rho_ = rho, cap_ = cap;
  }
  const NodeSpec& node() const { return node_; }
  int nx() const override { return f_.nx(); }
  int nu() const override { return node_.nu(); }
  void calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;
  void calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;
  void valueProducts(const ActionData& d, const MatrixXX& V, MatrixXX& W, MatrixXX& FxVFx, MatrixUX& FuVFx,
                     MatrixUU& FuVFu) const override {
    f_.valueProducts(d.Fx, d.Fu, V, W, FxVFx, FuVFx, FuVFu);
  }

 private:
  const CentroidalFormulation& f_;
  NodeSpec node_;
  const NodeMultipliers* multipliers_ = nullptr;
  const AlPenalty *rho_ = nullptr, *cap_ = nullptr;
};

/// The terminal node: ℓ_x + ℓ_kin + ℓ_h (or their augmented terms) + ℓ_r at the node spec of node N (no control).
class CentroidalTerminalModel final : public ActionModel {
 public:
  explicit CentroidalTerminalModel(const CentroidalFormulation& f) : f_(f) {}
  void setNode(const NodeSpec& node) { node_ = node; }
  void setMultipliers(const NodeMultipliers* m, const AlPenalty* rho, const AlPenalty* cap) {
    multipliers_ = m, rho_ = rho, cap_ = cap;
  }
  int nx() const override { return f_.nx(); }
  int nu() const override { return 0; }
  void calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;
  void calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;

 private:
  const CentroidalFormulation& f_;
  NodeSpec node_;
  const NodeMultipliers* multipliers_ = nullptr;
  const AlPenalty *rho_ = nullptr, *cap_ = nullptr;
};

/// A step node of the footstep variant (eq. 17): r⁺ = r + Δr for the feet touching down; no cost.
class StepModel final : public ActionModel {
 public:
  explicit StepModel(const CentroidalFormulation& f) : f_(f) {}
  void setStep(const StepSpec& step) { step_ = step; }
  const StepSpec& step() const { return step_; }
  int nx() const override { return f_.nx(); }
  int nu() const override { return step_.nu(); }
  void calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;
  void calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override;

 private:
  const CentroidalFormulation& f_;
  StepSpec step_;
};

}  // namespace ocp
