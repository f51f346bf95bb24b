#pragma once
// The two forms of the filter loss L3 (kalman_filter.hpp, l3_loss), named as the CLI and the
// training records name them. Torch-free, for the training options.
#include <stdexcept>
#include <string>

namespace rall::core {

enum class L3Form {
  kDet,  // "det": the paper's L3, e^T Σ^-1 e + det_weight * det(Σ)
  kNll,  // "nll": the Gaussian negative log-likelihood, e^T Σ^-1 e + log det(Σ)
};

inline const char* l3_form_name(L3Form form) {
  return form == L3Form::kNll ? "nll" : "det";
}

// Throws std::invalid_argument naming the two forms.
inline L3Form l3_form_from_name(const std::string& name) {
  if (name == "det") return L3Form::kDet;
  if (name == "nll") return L3Form::kNll;
  throw std::invalid_argument("L3 form must be det or nll, got '" + name + "'");
}

}  // namespace rall::core
