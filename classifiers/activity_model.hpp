// kinema — the compact activity model the core evaluates.
//
// A model is plain data: structs of const pointers and sizes, so that a
// trained model can be constant data in flash (classifiers/training/ writes it
// as C++ source) or arrays a host loader owns. Three forms, all exported from
// OpenCV's ml module and checked against it (tests/apps/activity_model_test):
//   * kForest: random trees (cv::ml::RTrees); each tree's leaf holds a class
//     index; the probability of a class is its share of the votes.
//   * kBoost: one-vs-rest boosted trees (cv::ml::Boost, Real AdaBoost, one
//     binary ensemble per class); a leaf holds a weak response, a class's
//     score F is the sum over its trees (half the log-odds), p = softmax(2 F).
//   * kMlp: a multilayer perceptron (cv::ml::ANN_MLP, symmetric sigmoid
//     f(x) = beta (1 - e^-ax) / (1 + e^-ax) on every layer, OpenCV's input and
//     output scaling); scaled outputs (trained on one-hot 0/1) clamped to [0, 1] and normalised.
//     An ensemble of mlp_members such nets (same layer sizes, each its own
//     initialisation) averages their normalised outputs: averaging independently
//     initialised nets cuts the variance of one fit's local optimum.
// Trees are flat arrays in pre-order: a node's left child is the next node,
// its right child `right` nodes further on.
//
// Core rules: no heap, no exceptions; evaluation is bounded by the model's
// size (tree depth, layer widths).
#pragma once
#include <cmath>
#include <cstdint>

#include "engine/positive_finite.hpp"

namespace kinema {

constexpr int kMaxActivityClasses = 16;
constexpr int kMaxMlpWidth = 128;  ///< widest MLP layer the core evaluates
constexpr int kMaxMlpLayers = 4;   ///< weight layers (hidden layers + output)
constexpr int kMaxMlpMembers = 8;  ///< most nets an MLP ensemble averages
/// How far a stored probability row may sum from 1 (9-digit floats summed in float).
constexpr float kProbabilitySumTolerance = 1e-3f;

enum class ActivityModelKind : uint8_t { kForest, kBoost, kMlp };

/// How the features were computed: must match features/activity_features.
struct ActivityFeatureConfig {
  uint16_t version = 0;        ///< kActivityFeatureVersion at training
  uint16_t feature_count = 0;  ///< ActivityFeatures::kFeatureCount at training
  float rate_hz = 0.0f;        ///< internal rate, Hz
  float window_s = 0.0f;       ///< window length, s
  float hop_s = 0.0f;          ///< hop, s
  /// ActivityFeatureSettings::spectrum_decimation; 0 = not given (1). Last,
  /// so that the C++ source of a model without it stays as it was.
  uint8_t spectrum_decimation = 0;
};

/// The spectrum decimation a model's features were computed with.
inline int activity_spectrum_decimation(const ActivityFeatureConfig& c) {
  return c.spectrum_decimation > 0 ? c.spectrum_decimation : 1;
}

struct ActivityTreeNode {
  int16_t feature;  ///< feature index compared; kLeaf for a leaf
  uint16_t right;   ///< offset from this node to its right child (left = next node)
  float value;      ///< split: go left when x[feature] <= value; leaf: class index or response
  static constexpr int16_t kLeaf = -1;
};

struct ActivityModel {
  ActivityModelKind kind = ActivityModelKind::kForest;
  ActivityFeatureConfig features;
  uint16_t class_count = 0;
  const char* const* labels = nullptr;  ///< class_count label strings (the data's, verbatim)

  // kForest, kBoost
  uint16_t tree_count = 0;
  const uint32_t* tree_offsets = nullptr;  ///< first node of each tree
  const ActivityTreeNode* nodes = nullptr;
  uint32_t node_count = 0;
  const uint16_t* tree_class = nullptr;    ///< kBoost: the class each tree scores

  // kMlp: layer_sizes[0] inputs ... layer_sizes[layer_count] outputs; layer l's
  // weights are (in + 1) x out, row-major, the last row the bias. With
  // mlp_members > 1 (below) the members' weights, input scales and output
  // scales are stored one member after another.
  uint8_t layer_count = 0;
  const uint16_t* layer_sizes = nullptr;
  const float* weights = nullptr;
  uint32_t weight_count = 0;
  const float* input_scale = nullptr;   ///< 2 per input and member: x' = x * scale + shift
  const float* output_scale = nullptr;  ///< 2 per output and member: y' = y * scale + shift
  float activation_alpha = 0.0f;
  float activation_beta = 0.0f;

  /// Windows in a row a new activity must win before the classifier reports
  /// it, as chosen by the model's row-by-row cross-validation (it depends on
  /// the hop: one 0.1 s hop vs two 0.32 s hops); 0 = not given.
  uint8_t confirm_windows = 0;
  /// Windows evaluated every this many hops (ActivityFeatureSettings::
  /// window_stride_hops), as the cross-validation was scored; 0 = not given (1).
  uint8_t window_stride_hops = 0;

  /// Temporal model of the activities, learned from the training labels (both
  /// nullptr = none: the classifier decides on each window's probabilities).
  /// transitions: class_count x class_count, row-major, P(class j at the next
  /// classified window | class i now), rows summing to 1 (a forward filter,
  /// ActivityClassifier). class_prior: class_count shares of the training
  /// windows, which turn the model's posteriors into scaled likelihoods
  /// p(class | x) / p(class) (Bourlard & Morgan's hybrid HMM).
  const float* transitions = nullptr;
  const float* class_prior = nullptr;
  /// Exponent on each window's scaled likelihoods in the filter, as the
  /// cross-validation chose it: overlapping windows share most of their
  /// samples, so each is less than one independent piece of evidence; 0 = not
  /// given (1).
  float evidence_exponent = 0.0f;

  /// class_count multiplicative weights on each window's class probabilities
  /// (renormalised) before anything is decided on them — the argmax, the
  /// margin crossing that dates a change, the filter —, chosen by the trainer
  /// to maximise row-by-row macro F1 on out-of-fold predictions: the trees'
  /// argmax maximises accuracy, which favours the long, common classes, while
  /// macro F1 weighs every class alike. nullptr = none (all 1).
  const float* class_weights = nullptr;
  /// class_count minimum durations, in classified windows: once a change to
  /// class c is reported, no other class is reported before c has been in
  /// force for min_windows[c] windows (a class that wins meanwhile is reported
  /// when the hold ends, dated where it began), chosen by the trainer on
  /// out-of-fold predictions; a hold against the flicker at a boundary that
  /// costs latency, not dating. nullptr = none.
  const uint8_t* min_windows = nullptr;

  /// kMlp: nets averaged (1 to kMaxMlpMembers), all with layer_sizes; 0 = 1.
  /// After the fields above, so that the C++ source of a model without it
  /// stays as it was.
  uint8_t mlp_members = 0;

  /// class_count lead-in classes, learned from the training labels: a class
  /// c that is a transition out of one state (standing_up: from seated) gets
  /// that state p as lead_in[c]; when the first activity a stream reports
  /// (after its start or a hole the features cannot bridge) is c, the stream
  /// began in p, so the classifier reports p from the first sample and c
  /// from the centre of the window that began c's run, instead of c from the
  /// first sample. kNoLeadIn (-1) = none for that class; nullptr = none at
  /// all (a model file without the record). Last, for the same reason.
  const int8_t* lead_in = nullptr;
  static constexpr int8_t kNoLeadIn = -1;
};

/// Nets an MLP model averages (ActivityModel::mlp_members, 0 read as 1).
inline uint32_t activity_mlp_members(const ActivityModel& m) { return m.mlp_members > 1 ? m.mlp_members : 1u; }

/// Size of the model's arrays in bytes (what it costs in flash).
inline uint32_t activity_model_bytes(const ActivityModel& m) {
  uint32_t bytes = static_cast<uint32_t>(sizeof(ActivityModel));
  for (uint16_t i = 0; i < m.class_count && m.labels != nullptr; ++i) {
    uint32_t n = 1;
    for (const char* c = m.labels[i]; *c != '\0'; ++c) ++n;
    bytes += n + static_cast<uint32_t>(sizeof(const char*));
  }
  bytes += m.tree_count * static_cast<uint32_t>(sizeof(uint32_t));
  bytes += m.node_count * static_cast<uint32_t>(sizeof(ActivityTreeNode));
  if (m.tree_class != nullptr) bytes += m.tree_count * static_cast<uint32_t>(sizeof(uint16_t));
  if (m.transitions != nullptr) bytes += (m.class_count + 1u) * m.class_count * static_cast<uint32_t>(sizeof(float));
  if (m.class_weights != nullptr) bytes += m.class_count * static_cast<uint32_t>(sizeof(float));
  if (m.min_windows != nullptr) bytes += m.class_count;
  if (m.lead_in != nullptr) bytes += m.class_count;
  if (m.kind == ActivityModelKind::kMlp && m.layer_sizes != nullptr) {
    bytes += (m.layer_count + 1u) * static_cast<uint32_t>(sizeof(uint16_t));
    bytes += m.weight_count * static_cast<uint32_t>(sizeof(float));
    bytes += 2u * (m.layer_sizes[0] + m.layer_sizes[m.layer_count]) * activity_mlp_members(m) *
             static_cast<uint32_t>(sizeof(float));
  }
  return bytes;
}

/// Checks every index a model holds, once (a loader or the classifier calls
/// it), so that evaluation needs no checks. False names nothing: the host
/// loader gives the reason.
inline bool activity_model_valid(const ActivityModel& m, uint16_t feature_count) {
  if (m.class_count == 0 || m.class_count > kMaxActivityClasses || m.labels == nullptr) return false;
  if (m.features.feature_count != feature_count) return false;
  for (uint16_t i = 0; i < m.class_count; ++i) {
    if (m.labels[i] == nullptr) return false;
  }
  if ((m.transitions == nullptr) != (m.class_prior == nullptr)) return false;
  if (m.lead_in != nullptr) {
    // Another class of the model, or none.
    for (uint16_t c = 0; c < m.class_count; ++c) {
      const int p = m.lead_in[c];
      if (p != ActivityModel::kNoLeadIn && (p < 0 || p >= m.class_count || p == c)) return false;
    }
  }
  if (m.class_weights != nullptr) {
    // Positive and finite: they scale probabilities that are then renormalised.
    for (uint16_t i = 0; i < m.class_count; ++i) {
      if (!positive_finite(m.class_weights[i])) return false;
    }
  }
  if (m.transitions != nullptr) {
    // Probabilities: each row and the prior sum to 1; every prior share is
    // positive (it divides).
    float prior_sum = 0.0f;
    for (uint16_t i = 0; i < m.class_count; ++i) {
      if (!(m.class_prior[i] > 0.0f && m.class_prior[i] <= 1.0f)) return false;
      prior_sum += m.class_prior[i];
      float row_sum = 0.0f;
      for (uint16_t j = 0; j < m.class_count; ++j) {
        const float a = m.transitions[i * m.class_count + j];
        if (!(a >= 0.0f && a <= 1.0f)) return false;
        row_sum += a;
      }
      if (std::fabs(row_sum - 1.0f) > kProbabilitySumTolerance) return false;
    }
    if (std::fabs(prior_sum - 1.0f) > kProbabilitySumTolerance) return false;
  }
  if (m.kind == ActivityModelKind::kMlp) {
    if (m.layer_count == 0 || m.layer_count > kMaxMlpLayers || m.layer_sizes == nullptr ||
        m.weights == nullptr || m.input_scale == nullptr || m.output_scale == nullptr) {
      return false;
    }
    if (m.layer_sizes[0] != feature_count || m.layer_sizes[m.layer_count] != m.class_count) return false;
    if (m.mlp_members > kMaxMlpMembers) return false;
    uint32_t need = 0;
    for (uint8_t l = 0; l < m.layer_count; ++l) {
      if (m.layer_sizes[l] == 0 || m.layer_sizes[l] > kMaxMlpWidth || m.layer_sizes[l + 1] == 0 ||
          m.layer_sizes[l + 1] > kMaxMlpWidth) {
        return false;
      }
      need += (m.layer_sizes[l] + 1u) * m.layer_sizes[l + 1];
    }
    return need * activity_mlp_members(m) == m.weight_count;
  }
  if (m.tree_count == 0 || m.tree_offsets == nullptr || m.nodes == nullptr) return false;
  if (m.kind == ActivityModelKind::kBoost && m.tree_class == nullptr) return false;
  for (uint16_t t = 0; t < m.tree_count; ++t) {
    const uint32_t begin = m.tree_offsets[t];
    const uint32_t end = t + 1 < m.tree_count ? m.tree_offsets[t + 1] : m.node_count;
    if (begin >= end || end > m.node_count) return false;
    if (m.kind == ActivityModelKind::kBoost && m.tree_class[t] >= m.class_count) return false;
    for (uint32_t i = begin; i < end; ++i) {
      const ActivityTreeNode& n = m.nodes[i];
      if (n.feature == ActivityTreeNode::kLeaf) {
        if (m.kind == ActivityModelKind::kForest &&
            !(n.value >= 0.0f && n.value < static_cast<float>(m.class_count))) {
          return false;
        }
        continue;
      }
      // A split needs both children inside its tree; pre-order puts them after it.
      if (n.feature < 0 || n.feature >= static_cast<int16_t>(feature_count)) return false;
      if (i + 1 >= end || n.right < 2 || i + n.right >= end) return false;
    }
  }
  return true;
}

/// Leaf of one tree for the feature vector x.
inline const ActivityTreeNode& activity_tree_leaf(const ActivityTreeNode* node, const float* x) {
  while (node->feature != ActivityTreeNode::kLeaf) {
    node += x[node->feature] <= node->value ? 1 : node->right;
  }
  return *node;
}

namespace detail {

/// tanh(h) rounds to +-1 in float beyond |h| = 9 (1 - tanh 9 = 3e-8).
constexpr float kMlpTanhSaturation = 9.0f;
/// Below this |h| tanh is taken from its series h - h^3/3 + 2h^5/15.
constexpr float kMlpTanhSeriesBelow = 0.05f;

/// One MLP layer: out = beta tanh(alpha / 2 (W^T in + bias)), W stored input
/// by input (row i: its n_out weights), the bias row after them. The
/// restrict-qualified pointers let the output loop vectorise: in, w and out
/// never overlap (two stack buffers and the model's constant weights).
inline void mlp_layer(const float* __restrict in, uint16_t n_in, const float* __restrict w, uint16_t n_out,
                      float alpha, float beta, float* __restrict out) {
  const float* __restrict bias = w + n_in * n_out;
  for (uint16_t j = 0; j < n_out; ++j) out[j] = bias[j];
  for (uint16_t i = 0; i < n_in; ++i) {
    const float xi = in[i];
    const float* __restrict row = w + i * n_out;
    for (uint16_t j = 0; j < n_out; ++j) out[j] += xi * row[j];
  }
  // beta (1 - e^-ax) / (1 + e^-ax) = beta tanh(ax / 2): through expf, about
  // a third of tanhf's cost, as 1 - 2 / (e^2h + 1); below kMlpTanhSeriesBelow
  // by its series instead, where that form would cancel (error < 1e-10).
  // |h| is held below kMlpTanhSaturation, where tanh is 1 in float, so that
  // expf cannot overflow.
  for (uint16_t j = 0; j < n_out; ++j) {
    float h = 0.5f * alpha * out[j];
    h = h > kMlpTanhSaturation ? kMlpTanhSaturation : (h < -kMlpTanhSaturation ? -kMlpTanhSaturation : h);
    const float h2 = h * h;
    const float t = h2 < kMlpTanhSeriesBelow * kMlpTanhSeriesBelow
                        ? h * (1.0f - h2 * (1.0f / 3.0f - h2 * (2.0f / 15.0f)))
                        : 1.0f - 2.0f / (std::exp(2.0f * h) + 1.0f);
    out[j] = beta * t;
  }
}

/// One net of a valid kMlp model (its input scale, weights and output scale):
/// its normalised outputs into probs (class_count values); returns its class.
inline uint16_t mlp_member_predict(const ActivityModel& m, const float* x, const float* input_scale,
                                   const float* weights, const float* output_scale, float* probs) {
  const uint16_t k = m.class_count;
  float a[kMaxMlpWidth], b[kMaxMlpWidth];
  for (uint16_t i = 0; i < m.layer_sizes[0]; ++i) a[i] = x[i] * input_scale[2 * i] + input_scale[2 * i + 1];
  const float* w = weights;
  float* in = a;
  float* out = b;
  for (uint8_t l = 0; l < m.layer_count; ++l) {
    const uint16_t n_in = m.layer_sizes[l], n_out = m.layer_sizes[l + 1];
    mlp_layer(in, n_in, w, n_out, m.activation_alpha, m.activation_beta, out);
    w += (n_in + 1) * n_out;
    float* t = in;
    in = out;
    out = t;
  }
  // Trained on one-hot 0/1 targets: the scaled output estimates the
  // probability; clamp to [0, 1] and normalise.
  float sum = 0.0f;
  for (uint16_t c = 0; c < k; ++c) {
    const float y = in[c] * output_scale[2 * c] + output_scale[2 * c + 1];
    probs[c] = y < 0.0f ? 0.0f : (y > 1.0f ? 1.0f : y);
    sum += probs[c];
  }
  uint16_t best = 0;
  for (uint16_t c = 1; c < k; ++c) {
    // argmax on the raw outputs: the clamped ones may tie.
    if (in[c] * output_scale[2 * c] + output_scale[2 * c + 1] >
        in[best] * output_scale[2 * best] + output_scale[2 * best + 1]) {
      best = c;
    }
  }
  if (sum > 0.0f) {
    for (uint16_t c = 0; c < k; ++c) probs[c] /= sum;
  } else {
    for (uint16_t c = 0; c < k; ++c) probs[c] = 0.0f;
    probs[best] = 1.0f;  // every output at or below 0: the least negative wins outright
  }
  return best;
}

}  // namespace detail

/// Normalised outputs (class_count values into `probs`) of net `member` (below
/// activity_mlp_members) of a valid kMlp model for the feature vector x;
/// returns its class.
inline uint16_t activity_mlp_member_predict(const ActivityModel& m, uint32_t member, const float* x, float* probs) {
  const uint32_t member_weights = m.weight_count / activity_mlp_members(m);
  return detail::mlp_member_predict(m, x, m.input_scale + 2u * m.layer_sizes[0] * member,
                                    m.weights + member_weights * member, m.output_scale + 2u * m.class_count * member,
                                    probs);
}

/// Class probabilities (class_count values into `probs`) of a valid model for
/// the feature vector x (an MLP ensemble: the mean of every member's); returns
/// the most probable class.
inline uint16_t activity_model_predict(const ActivityModel& m, const float* x, float* probs) {
  const uint16_t k = m.class_count;
  for (uint16_t c = 0; c < k; ++c) probs[c] = 0.0f;
  if (m.kind == ActivityModelKind::kMlp) {
    const uint32_t members = activity_mlp_members(m);
    if (members == 1) return detail::mlp_member_predict(m, x, m.input_scale, m.weights, m.output_scale, probs);
    float member_probs[kMaxActivityClasses];
    for (uint32_t e = 0; e < members; ++e) {
      activity_mlp_member_predict(m, e, x, member_probs);
      for (uint16_t c = 0; c < k; ++c) probs[c] += member_probs[c];
    }
    const float inv = 1.0f / static_cast<float>(members);
    uint16_t best = 0;
    for (uint16_t c = 0; c < k; ++c) {
      probs[c] *= inv;
      if (probs[c] > probs[best]) best = c;  // ties: the lower class
    }
    return best;
  }
  for (uint16_t t = 0; t < m.tree_count; ++t) {
    const ActivityTreeNode& leaf = activity_tree_leaf(m.nodes + m.tree_offsets[t], x);
    if (m.kind == ActivityModelKind::kForest) {
      probs[static_cast<uint16_t>(leaf.value)] += 1.0f;
    } else {
      probs[m.tree_class[t]] += leaf.value;
    }
  }
  uint16_t best = 0;
  for (uint16_t c = 1; c < k; ++c) {
    if (probs[c] > probs[best]) best = c;  // ties: the lower class, as OpenCV's vote
  }
  if (m.kind == ActivityModelKind::kForest) {
    const float inv = 1.0f / static_cast<float>(m.tree_count);
    for (uint16_t c = 0; c < k; ++c) probs[c] *= inv;
  } else {
    // Softmax of 2F (F: half the log-odds of each class against the rest),
    // shifted by the best score so that exp() cannot overflow.
    const float top = probs[best];
    float sum = 0.0f;
    for (uint16_t c = 0; c < k; ++c) {
      probs[c] = std::exp(2.0f * (probs[c] - top));
      sum += probs[c];
    }
    for (uint16_t c = 0; c < k; ++c) probs[c] /= sum;
  }
  return best;
}

}  // namespace kinema
