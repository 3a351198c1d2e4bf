// kinema training (host) — fits an activity model with OpenCV's ml module on
// window feature vectors, predicts with OpenCV (for cross-validation and the
// core-vs-OpenCV test) and exports what the core can evaluate.
//
// Model types: random trees (cv::ml::RTrees), one-vs-rest boosted trees
// (cv::ml::Boost is binary; Real AdaBoost per class), an RBF support vector
// machine (cv::ml::SVM on standardised features; cross-validated for
// comparison, not exportable: its support vectors are far beyond a firmware
// budget), and a multilayer perceptron (cv::ml::ANN_MLP).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "classifiers/training/activity_model_file.hpp"

namespace kinema::training {

/// Window feature vectors with their class indices.
struct TrainingSet {
  int feature_count = 0;
  std::vector<float> x;  ///< rows() x feature_count, row-major
  std::vector<int> y;    ///< class index per row
  size_t rows() const { return y.size(); }
  const float* row(size_t i) const { return x.data() + i * static_cast<size_t>(feature_count); }
  void append(const TrainingSet& other, size_t i);
};

/// Highest TrainParams::seed of an MLP member (each costs a throwaway training
/// of one row, microseconds).
constexpr uint64_t kMaxMlpSeed = 10000;

enum class ModelType { kRTrees, kBoost, kSvm, kMlp };
const char* model_type_name(ModelType t);  ///< "rtrees", "boost", "svm", "mlp"
bool parse_model_type(const std::string& name, ModelType& out);

/// How the MLP's weights are fitted (cv::ml::ANN_MLP::RPROP, ::BACKPROP with
/// OpenCV's default step 0.1 and momentum 0.1).
enum class MlpMethod { kRprop, kBackprop };
const char* mlp_method_name(MlpMethod m);  ///< "rprop", "backprop"
bool parse_mlp_method(const std::string& name, MlpMethod& out);

struct TrainParams {
  int rtrees_trees = 40;       ///< trees in the forest
  int rtrees_max_depth = 14;   ///< deepest split level
  int rtrees_min_samples = 5;  ///< a node with fewer samples is a leaf
  int boost_weak_count = 60;   ///< trees per class
  int boost_max_depth = 3;
  double svm_c = 10.0;
  size_t svm_max_rows = 8000;  ///< training rows kept (even stride): SVM training is O(n^2)
  /// Widths of the MLP's hidden layers, input side first (1 to
  /// kMaxMlpLayers - 1 layers, each 1 to kMaxMlpWidth neurons: what the core
  /// evaluates). Default one layer of 48.
  std::vector<int> mlp_hidden = {48};
  int mlp_iterations = 300;  ///< most training epochs (fewer once an epoch changes the error by < 1e-5)
  MlpMethod mlp_method = MlpMethod::kRprop;
  float mlp_alpha = 2.0f / 3.0f;  ///< symmetric sigmoid slope (OpenCV's default)
  float mlp_beta = 1.7159f;       ///< symmetric sigmoid range (OpenCV's default)
  /// Independently initialised nets whose normalised outputs the MLP
  /// averages (1 to kMaxMlpMembers); member m is trained with seed + m.
  /// Default 1.
  int mlp_members = 1;
  /// Random draws. The MLP: OpenCV's ANN_MLP draws its initial weights and
  /// back-propagation's sample order from a generator of its own, reset to
  /// one fixed state by setLayerSizes (cv::theRNG does not reach it); seed s
  /// advances it by s - 1 throwaway trainings on one row first, so seed 1 is
  /// OpenCV's own start (kMaxMlpSeed at most). The forest: cv::theRNG.
  /// Default 1.
  uint64_t seed = 1;
  /// Feature indices the model may not use (`kinema train activity
  /// --drop-features`: features the core computes for another placement).
  /// The model is trained on the other columns only, so it is the model those
  /// columns alone give, and exported on the full feature vector: trees never
  /// reference the dropped indices, the MLP gives them zero weight and scale.
  /// Default none.
  std::vector<int> dropped_features;
};

class TrainedModel {
 public:
  virtual ~TrainedModel() = default;
  /// Class index OpenCV predicts for one feature vector.
  virtual int predict(const float* x) const = 0;
  /// The class probabilities OpenCV's outputs give for x (class count values),
  /// as the core forms them; false for a type that has none here (the trees:
  /// their votes and sums are checked through predict()).
  virtual bool probabilities(const float* /*x*/, std::vector<double>& /*out*/) const { return false; }
  /// Whether export() gives a core model.
  virtual bool exportable() const = 0;
  /// The core form (nullptr when not exportable); labels and the feature
  /// configuration are filled in.
  virtual std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>& labels,
                                                          const ActivityFeatureConfig& features) const = 0;
};

/// Class prior and transition probabilities (ActivityModel::class_prior,
/// ::transitions) counted from label sequences.
struct TemporalModel {
  std::vector<float> class_prior;  ///< class_count shares
  std::vector<float> transitions;  ///< class_count x class_count, rows sum to 1
};

/// `sequences`: the class index of every window of each recording in time
/// order (-1: a window of none of the classes, skipped over). Windows are
/// taken every `stride`-th, as the classifier evaluates them; one count is
/// added to every cell (Laplace), so that no transition unseen in training is
/// impossible to the filter.
TemporalModel estimate_temporal_model(const std::vector<const std::vector<int>*>& sequences, int class_count,
                                      int stride);

/// Share of a class's segments that must follow one other class for that
/// class to be its lead-in (derive_lead_ins): "nearly always", leaving room
/// for a few labelling slips without taking a mere majority for a rule.
constexpr double kLeadInMinShare = 0.95;

/// What derive_lead_ins found, per class.
struct LeadIns {
  std::vector<int8_t> lead_in;      ///< ActivityModel::lead_in: the class's lead-in, or kNoLeadIn
  std::vector<int> first_segments;  ///< recordings whose first segment is the class
  std::vector<int> followers;       ///< the class's segments after a recording's first
  std::vector<int> predecessor;     ///< the class most of those follow (-1: none)
  std::vector<int> from_predecessor;  ///< how many of them follow it
  bool any() const;                 ///< whether some class has a lead-in
};

/// Lead-in classes (ActivityModel::lead_in) from the label rows of training
/// recordings: `rows`, the class index of every labelled row of each
/// recording in time order (-1: a label outside the model's classes, or
/// none). A segment is a run of one class; a recording's first segment is
/// its first of a model class. A segment follows p's only when its first row
/// comes right after p's last: one entered from rows of another label (an
/// unlabelled gap, a posture transition the model leaves out, as between
/// HAPT's activities) was not seen entered from any class, and counts
/// against every p. Class c gets lead-in p when
///   (a) no recording's first segment is c (a stream can begin in it), and
///   (b) at least kLeadInMinShare of c's segments after the first follow
///       p's directly (and at least one does);
/// that is, c is entered from p and only from p: a transition out of p.
/// (Skipping the other labels instead gave HAPT "walking after lying" and
/// "upstairs after downstairs": its protocol's order across the gaps, not a
/// transition.)
LeadIns derive_lead_ins(const std::vector<const std::vector<int>*>& rows, int class_count,
                        double min_share = kLeadInMinShare);

std::unique_ptr<TrainedModel> train_model(ModelType type, const TrainingSet& data, int class_count,
                                          const TrainParams& params);

}  // namespace kinema::training
