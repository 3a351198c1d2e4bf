#include "classifiers/training/activity_trainer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <stdexcept>

namespace kinema::training {
namespace {

using cv::Mat;
using cv::Ptr;

/// Smallest feature spread used for standardisation (constant features).
constexpr double kMinStd = 1e-6;
constexpr double kMlpEpsilon = 1e-5;

Mat samples_of(const TrainingSet& d) {
  return Mat(static_cast<int>(d.rows()), d.feature_count, CV_32F, const_cast<float*>(d.x.data())).clone();
}

/// Flattens the OpenCV trees under `roots` into pre-order core nodes.
void flatten_trees(const cv::ml::DTrees& trees, HostActivityModel& out, const std::function<int(int)>& tree_class) {
  const std::vector<int>& roots = trees.getRoots();
  const std::vector<cv::ml::DTrees::Node>& nodes = trees.getNodes();
  const std::vector<cv::ml::DTrees::Split>& splits = trees.getSplits();
  std::function<void(int)> emit = [&](int idx) {
    const cv::ml::DTrees::Node& n = nodes[idx];
    const size_t at = out.nodes.size();
    if (n.split < 0) {
      out.nodes.push_back(ActivityTreeNode{ActivityTreeNode::kLeaf, 0, static_cast<float>(n.value)});
      return;
    }
    const cv::ml::DTrees::Split& s = splits[n.split];
    // OpenCV goes left when x <= c, right otherwise; `inversed` swaps them.
    const int left = s.inversed ? n.right : n.left;
    const int right = s.inversed ? n.left : n.right;
    out.nodes.push_back(ActivityTreeNode{static_cast<int16_t>(s.varIdx), 0, s.c});
    emit(left);
    const size_t offset = out.nodes.size() - at;
    if (offset > UINT16_MAX) throw std::runtime_error("tree too large for the core's 16-bit child offsets");
    out.nodes[at].right = static_cast<uint16_t>(offset);
    emit(right);
  };
  for (size_t t = 0; t < roots.size(); ++t) {
    out.tree_offsets.push_back(static_cast<uint32_t>(out.nodes.size()));
    if (tree_class) out.tree_class.push_back(static_cast<uint16_t>(tree_class(static_cast<int>(t))));
    emit(roots[t]);
  }
}

std::unique_ptr<HostActivityModel> base_model(ActivityModelKind kind, const std::vector<std::string>& labels,
                                              const ActivityFeatureConfig& features) {
  auto m = std::make_unique<HostActivityModel>();
  m->kind = kind;
  m->labels = labels;
  m->features = features;
  return m;
}

class RTreesModel final : public TrainedModel {
 public:
  RTreesModel(const TrainingSet& d, const TrainParams& p) {
    model_ = cv::ml::RTrees::create();
    model_->setMaxDepth(p.rtrees_max_depth);
    model_->setMinSampleCount(p.rtrees_min_samples);
    model_->setActiveVarCount(0);  // sqrt(features), Breiman's default
    model_->setCalculateVarImportance(false);
    model_->setUseSurrogates(false);
    model_->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, p.rtrees_trees, 0));
    Mat responses(static_cast<int>(d.rows()), 1, CV_32S, const_cast<int*>(d.y.data()));
    cv::theRNG().state = p.seed;
    model_->train(cv::ml::TrainData::create(samples_of(d), cv::ml::ROW_SAMPLE, responses.clone()));
  }
  int predict(const float* x) const override {
    Mat s(1, static_cast<int>(model_->getVarCount()), CV_32F, const_cast<float*>(x));
    return static_cast<int>(std::lround(model_->predict(s)));
  }
  bool exportable() const override { return true; }
  std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>& labels,
                                                  const ActivityFeatureConfig& f) const override {
    auto m = base_model(ActivityModelKind::kForest, labels, f);
    flatten_trees(*model_, *m, nullptr);
    return m;
  }

 private:
  Ptr<cv::ml::RTrees> model_;
};

class BoostModel final : public TrainedModel {
 public:
  BoostModel(const TrainingSet& d, int classes, const TrainParams& p) {
    const Mat samples = samples_of(d);
    for (int c = 0; c < classes; ++c) {
      Ptr<cv::ml::Boost> b = cv::ml::Boost::create();
      b->setBoostType(cv::ml::Boost::REAL);
      b->setWeakCount(p.boost_weak_count);
      b->setMaxDepth(p.boost_max_depth);
      b->setUseSurrogates(false);
      // No weight trimming (OpenCV's default 0.95 leaves out the samples
      // whose weights fell below 5 % of the total): on well-separated data a
      // node can then keep no weight at all, and OpenCV 4.6 asserts
      // (tree.cpp calcValue, fabs(sumw) > 0) instead of training.
      b->setWeightTrimRate(0.0);
      Mat responses(static_cast<int>(d.rows()), 1, CV_32S);
      for (size_t i = 0; i < d.rows(); ++i) responses.at<int>(static_cast<int>(i)) = d.y[i] == c ? 1 : 0;
      b->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses));
      per_class_.push_back(b);
    }
  }
  int predict(const float* x) const override {
    Mat s(1, per_class_[0]->getVarCount(), CV_32F, const_cast<float*>(x));
    int best = 0;
    float best_score = 0.0f;
    for (size_t c = 0; c < per_class_.size(); ++c) {
      // The sum of the weak responses needs an output array and PREDICT_SUM
      // (OpenCV 4.6 returns the class label otherwise).
      Mat out;
      per_class_[c]->predict(s, out, cv::ml::StatModel::RAW_OUTPUT | cv::ml::DTrees::PREDICT_SUM);
      const float score = out.at<float>(0);
      if (c == 0 || score > best_score) {
        best = static_cast<int>(c);
        best_score = score;
      }
    }
    return best;
  }
  bool exportable() const override { return true; }
  std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>& labels,
                                                  const ActivityFeatureConfig& f) const override {
    auto m = base_model(ActivityModelKind::kBoost, labels, f);
    for (size_t c = 0; c < per_class_.size(); ++c) {
      flatten_trees(*per_class_[c], *m, [c](int) { return static_cast<int>(c); });
    }
    return m;
  }

 private:
  std::vector<Ptr<cv::ml::Boost>> per_class_;
};

class SvmModel final : public TrainedModel {
 public:
  SvmModel(const TrainingSet& d, const TrainParams& p) {
    const size_t stride = d.rows() > p.svm_max_rows ? (d.rows() + p.svm_max_rows - 1) / p.svm_max_rows : 1;
    TrainingSet sub;
    sub.feature_count = d.feature_count;
    for (size_t i = 0; i < d.rows(); i += stride) sub.append(d, i);
    mean_.assign(d.feature_count, 0.0);
    inv_std_.assign(d.feature_count, 0.0);
    for (size_t i = 0; i < sub.rows(); ++i) {
      for (int j = 0; j < d.feature_count; ++j) mean_[j] += sub.row(i)[j];
    }
    for (double& m : mean_) m /= static_cast<double>(sub.rows());
    for (size_t i = 0; i < sub.rows(); ++i) {
      for (int j = 0; j < d.feature_count; ++j) inv_std_[j] += std::pow(sub.row(i)[j] - mean_[j], 2);
    }
    for (double& s : inv_std_) s = 1.0 / std::max(kMinStd, std::sqrt(s / static_cast<double>(sub.rows())));
    Mat samples(static_cast<int>(sub.rows()), d.feature_count, CV_32F);
    for (size_t i = 0; i < sub.rows(); ++i) standardise(sub.row(i), samples.ptr<float>(static_cast<int>(i)));
    Mat responses(static_cast<int>(sub.rows()), 1, CV_32S, sub.y.data());
    model_ = cv::ml::SVM::create();
    model_->setType(cv::ml::SVM::C_SVC);
    model_->setKernel(cv::ml::SVM::RBF);
    model_->setC(p.svm_c);
    model_->setGamma(1.0 / d.feature_count);
    model_->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses.clone()));
  }
  int predict(const float* x) const override {
    Mat s(1, static_cast<int>(mean_.size()), CV_32F);
    standardise(x, s.ptr<float>(0));
    return static_cast<int>(std::lround(model_->predict(s)));
  }
  bool exportable() const override { return false; }
  std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>&,
                                                  const ActivityFeatureConfig&) const override {
    return nullptr;
  }

 private:
  void standardise(const float* x, float* out) const {
    for (size_t j = 0; j < mean_.size(); ++j) out[j] = static_cast<float>((x[j] - mean_[j]) * inv_std_[j]);
  }
  std::vector<double> mean_, inv_std_;
  Ptr<cv::ml::SVM> model_;
};

/// Advances the private generator of a freshly laid-out ANN_MLP by `draws`
/// throwaway trainings on the first row (TrainParams::seed): each draws a full
/// set of initial weights from it.
void advance_mlp_generator(cv::ml::ANN_MLP& net, const Mat& samples, const Mat& targets, uint64_t draws) {
  if (draws == 0) return;
  const cv::TermCriteria kept = net.getTermCriteria();
  net.setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, 1, 0.0));
  const Ptr<cv::ml::TrainData> one = cv::ml::TrainData::create(samples.rowRange(0, 1).clone(), cv::ml::ROW_SAMPLE,
                                                               targets.rowRange(0, 1).clone());
  for (uint64_t i = 0; i < draws; ++i) net.train(one);
  net.setTermCriteria(kept);
}

/// mlp_members nets of one architecture, member m from seed + m; the
/// prediction averages their normalised outputs, as the core does.
class MlpModel final : public TrainedModel {
 public:
  MlpModel(const TrainingSet& d, int classes, const TrainParams& p) : params_(p) {
    if (p.mlp_members < 1 || p.mlp_members > kMaxMlpMembers) throw std::runtime_error("MLP member count out of range");
    if (p.seed < 1 || p.seed + static_cast<uint64_t>(p.mlp_members) - 1 > kMaxMlpSeed) {
      throw std::runtime_error("MLP seed out of range");
    }
    std::vector<int> layers = {d.feature_count};
    layers.insert(layers.end(), p.mlp_hidden.begin(), p.mlp_hidden.end());
    layers.push_back(classes);
    const Mat samples = samples_of(d);
    Mat targets = Mat::zeros(static_cast<int>(d.rows()), classes, CV_32F);
    for (size_t i = 0; i < d.rows(); ++i) targets.at<float>(static_cast<int>(i), d.y[i]) = 1.0f;
    const Ptr<cv::ml::TrainData> data = cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, targets);
    for (int member = 0; member < p.mlp_members; ++member) {
      Ptr<cv::ml::ANN_MLP> net = cv::ml::ANN_MLP::create();
      net->setLayerSizes(layers);
      net->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, p.mlp_alpha, p.mlp_beta);
      net->setTrainMethod(p.mlp_method == MlpMethod::kBackprop ? cv::ml::ANN_MLP::BACKPROP : cv::ml::ANN_MLP::RPROP);
      net->setTermCriteria(
          cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, p.mlp_iterations, kMlpEpsilon));
      advance_mlp_generator(*net, samples, targets, p.seed - 1 + static_cast<uint64_t>(member));
      net->train(data);
      nets_.push_back(net);
    }
  }
  int predict(const float* x) const override {
    if (nets_.size() == 1) {
      // One net: the argmax of its raw outputs (the clamped ones may tie).
      Mat out;
      nets_[0]->predict(Mat(1, nets_[0]->getLayerSizes().at<int>(0), CV_32F, const_cast<float*>(x)), out);
      cv::Point best;
      cv::minMaxLoc(out, nullptr, nullptr, nullptr, &best);
      return best.x;
    }
    std::vector<double> p;
    probabilities(x, p);
    return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
  }
  /// The mean over the nets of their outputs clamped to [0, 1] and
  /// normalised (activity_model_predict); a net whose outputs are all at or
  /// below 0 gives its largest one probability 1.
  bool probabilities(const float* x, std::vector<double>& mean) const override {
    const Mat s(1, nets_[0]->getLayerSizes().at<int>(0), CV_32F, const_cast<float*>(x));
    Mat out;
    for (const Ptr<cv::ml::ANN_MLP>& net : nets_) {
      net->predict(s, out);
      if (mean.empty()) mean.assign(static_cast<size_t>(out.cols), 0.0);
      std::vector<double> p(mean.size());
      double total = 0.0;
      for (size_t c = 0; c < p.size(); ++c) {
        p[c] = std::min(1.0, std::max(0.0, static_cast<double>(out.at<float>(0, static_cast<int>(c)))));
        total += p[c];
      }
      if (total <= 0.0) {
        cv::Point best;
        cv::minMaxLoc(out, nullptr, nullptr, nullptr, &best);
        p[static_cast<size_t>(best.x)] = total = 1.0;
      }
      for (size_t c = 0; c < p.size(); ++c) mean[c] += p[c] / total / static_cast<double>(nets_.size());
    }
    return true;
  }
  bool exportable() const override { return true; }
  /// The members' arrays one after another (ActivityModel::mlp_members).
  std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>& labels,
                                                  const ActivityFeatureConfig& f) const override {
    auto m = base_model(ActivityModelKind::kMlp, labels, f);
    const Mat sizes = nets_[0]->getLayerSizes();
    const int layers = static_cast<int>(sizes.total());
    for (int i = 0; i < layers; ++i) m->layer_sizes.push_back(static_cast<uint16_t>(sizes.at<int>(i)));
    // OpenCV keeps weights[0] = input scaling, weights[1..L-1] the layers,
    // weights[L] = output scaling (all double).
    const auto append = [](const Mat& w, std::vector<float>& out) {
      for (int r = 0; r < w.rows; ++r) {
        for (int c = 0; c < w.cols; ++c) out.push_back(static_cast<float>(w.at<double>(r, c)));
      }
    };
    for (const Ptr<cv::ml::ANN_MLP>& net : nets_) {
      append(net->getWeights(0), m->input_scale);
      for (int l = 1; l < layers; ++l) append(net->getWeights(l), m->weights);
      append(net->getWeights(layers), m->output_scale);
    }
    m->mlp_members = nets_.size() > 1 ? static_cast<uint8_t>(nets_.size()) : 0;  // one net: as before ensembles
    m->activation_alpha = params_.mlp_alpha;
    m->activation_beta = params_.mlp_beta;
    return m;
  }

 private:
  TrainParams params_;
  std::vector<Ptr<cv::ml::ANN_MLP>> nets_;
};

/// A model trained on the kept columns of the feature vector (the others
/// dropped), predicting and exporting on the full one.
class KeptColumnsModel final : public TrainedModel {
 public:
  KeptColumnsModel(std::unique_ptr<TrainedModel> inner, std::vector<int> kept, int feature_count)
      : inner_(std::move(inner)), kept_(std::move(kept)), feature_count_(feature_count) {}
  static TrainingSet reduce(const TrainingSet& d, const std::vector<int>& kept) {
    TrainingSet r;
    r.feature_count = static_cast<int>(kept.size());
    r.y = d.y;
    r.x.reserve(d.rows() * kept.size());
    for (size_t i = 0; i < d.rows(); ++i) {
      for (int j : kept) r.x.push_back(d.row(i)[j]);
    }
    return r;
  }
  int predict(const float* x) const override { return inner_->predict(kept_columns(x).data()); }
  bool probabilities(const float* x, std::vector<double>& out) const override {
    return inner_->probabilities(kept_columns(x).data(), out);
  }
  bool exportable() const override { return inner_->exportable(); }
  std::unique_ptr<HostActivityModel> export_model(const std::vector<std::string>& labels,
                                                  const ActivityFeatureConfig& f) const override {
    auto m = inner_->export_model(labels, f);
    if (!m) return m;
    for (ActivityTreeNode& n : m->nodes) {
      if (n.feature != ActivityTreeNode::kLeaf) n.feature = static_cast<int16_t>(kept_[static_cast<size_t>(n.feature)]);
    }
    if (m->kind == ActivityModelKind::kMlp) {
      // Each member's first layer: one row of n_out weights per input, then
      // the bias row; a dropped input gets zero weights and a zero input scale.
      const size_t n_out = m->layer_sizes.size() > 1 ? m->layer_sizes[1] : 0;
      const size_t full = static_cast<size_t>(feature_count_);
      const size_t members = m->mlp_members > 0 ? m->mlp_members : 1;
      const size_t member_weights = m->weights.size() / members;
      std::vector<float> scale(2 * full * members, 0.0f), weights;
      for (size_t member = 0; member < members; ++member) {
        const float* in_scale = m->input_scale.data() + member * 2 * kept_.size();
        const auto in_w = m->weights.begin() + static_cast<std::ptrdiff_t>(member * member_weights);
        float* out_scale = scale.data() + member * 2 * full;
        const size_t first = weights.size();
        weights.resize(first + full * n_out, 0.0f);
        for (size_t k = 0; k < kept_.size(); ++k) {
          const size_t j = static_cast<size_t>(kept_[k]);
          out_scale[2 * j] = in_scale[2 * k];
          out_scale[2 * j + 1] = in_scale[2 * k + 1];
          std::copy(in_w + k * n_out, in_w + (k + 1) * n_out, weights.begin() + first + j * n_out);
        }
        weights.insert(weights.end(), in_w + kept_.size() * n_out, in_w + member_weights);
      }
      m->input_scale = std::move(scale);
      m->weights = std::move(weights);
      m->layer_sizes[0] = static_cast<uint16_t>(full);
    }
    return m;
  }

 private:
  std::vector<float> kept_columns(const float* x) const {
    std::vector<float> kept_x;
    kept_x.reserve(kept_.size());
    for (int j : kept_) kept_x.push_back(x[j]);
    return kept_x;
  }
  std::unique_ptr<TrainedModel> inner_;
  std::vector<int> kept_;
  int feature_count_;
};

std::unique_ptr<TrainedModel> train_all_columns(ModelType type, const TrainingSet& data, int class_count,
                                                const TrainParams& params) {
  switch (type) {
    case ModelType::kRTrees: return std::make_unique<RTreesModel>(data, params);
    case ModelType::kBoost: return std::make_unique<BoostModel>(data, class_count, params);
    case ModelType::kSvm: return std::make_unique<SvmModel>(data, params);
    case ModelType::kMlp: return std::make_unique<MlpModel>(data, class_count, params);
  }
  return nullptr;
}

}  // namespace

void TrainingSet::append(const TrainingSet& other, size_t i) {
  const float* r = other.row(i);
  x.insert(x.end(), r, r + feature_count);
  y.push_back(other.y[i]);
}

const char* model_type_name(ModelType t) {
  switch (t) {
    case ModelType::kRTrees: return "rtrees";
    case ModelType::kBoost: return "boost";
    case ModelType::kSvm: return "svm";
    case ModelType::kMlp: return "mlp";
  }
  return "?";
}

const char* mlp_method_name(MlpMethod m) { return m == MlpMethod::kBackprop ? "backprop" : "rprop"; }

bool parse_mlp_method(const std::string& name, MlpMethod& out) {
  for (MlpMethod m : {MlpMethod::kRprop, MlpMethod::kBackprop}) {
    if (name == mlp_method_name(m)) {
      out = m;
      return true;
    }
  }
  return false;
}

bool parse_model_type(const std::string& name, ModelType& out) {
  for (ModelType t : {ModelType::kRTrees, ModelType::kBoost, ModelType::kSvm, ModelType::kMlp}) {
    if (name == model_type_name(t)) {
      out = t;
      return true;
    }
  }
  return false;
}

TemporalModel estimate_temporal_model(const std::vector<const std::vector<int>*>& sequences, int class_count,
                                      int stride) {
  const size_t k = static_cast<size_t>(class_count);
  std::vector<double> counts(k * k, 1.0), windows(k, 1.0);
  const size_t step = stride < 1 ? 1 : static_cast<size_t>(stride);
  for (const std::vector<int>* seq : sequences) {
    int last = -1;
    for (size_t i = 0; i < seq->size(); i += step) {
      const int c = (*seq)[i];
      if (c < 0 || c >= class_count) continue;
      windows[static_cast<size_t>(c)] += 1.0;
      if (last >= 0) counts[static_cast<size_t>(last) * k + static_cast<size_t>(c)] += 1.0;
      last = c;
    }
  }
  TemporalModel t;
  double total = 0.0;
  for (double w : windows) total += w;
  for (double w : windows) t.class_prior.push_back(static_cast<float>(w / total));
  for (size_t i = 0; i < k; ++i) {
    double row = 0.0;
    for (size_t j = 0; j < k; ++j) row += counts[i * k + j];
    for (size_t j = 0; j < k; ++j) t.transitions.push_back(static_cast<float>(counts[i * k + j] / row));
  }
  return t;
}

bool LeadIns::any() const {
  return std::any_of(lead_in.begin(), lead_in.end(), [](int8_t p) { return p != ActivityModel::kNoLeadIn; });
}

LeadIns derive_lead_ins(const std::vector<const std::vector<int>*>& rows, int class_count, double min_share) {
  const size_t k = class_count < 0 ? 0 : static_cast<size_t>(class_count);
  std::vector<int> after(k * k, 0);  // after[c * k + p]: c's segments that follow p's
  LeadIns d;
  d.first_segments.assign(k, 0);
  d.followers.assign(k, 0);
  for (const std::vector<int>* seq : rows) {
    int previous = -1;    // the previous row's class (-1: another label, or none yet)
    bool opened = false;  // a row of a model class seen in this recording
    for (int c : *seq) {
      const bool in_classes = c >= 0 && c < class_count;
      if (in_classes && c != previous) {
        const size_t ci = static_cast<size_t>(c);
        if (!opened) {
          ++d.first_segments[ci];
        } else {
          ++d.followers[ci];
          if (previous >= 0) ++after[ci * k + static_cast<size_t>(previous)];
        }
        opened = true;
      }
      previous = in_classes ? c : -1;
    }
  }
  d.lead_in.assign(k, ActivityModel::kNoLeadIn);
  d.predecessor.assign(k, -1);
  d.from_predecessor.assign(k, 0);
  for (size_t c = 0; c < k; ++c) {
    const int* from = after.data() + c * k;
    for (size_t p = 0; p < k; ++p) {
      if (from[p] > d.from_predecessor[c]) {
        d.from_predecessor[c] = from[p];
        d.predecessor[c] = static_cast<int>(p);
      }
    }
    if (d.first_segments[c] == 0 && d.followers[c] > 0 &&
        d.from_predecessor[c] >= min_share * static_cast<double>(d.followers[c])) {
      d.lead_in[c] = static_cast<int8_t>(d.predecessor[c]);
    }
  }
  return d;
}

std::unique_ptr<TrainedModel> train_model(ModelType type, const TrainingSet& data, int class_count,
                                          const TrainParams& params) {
  if (data.rows() == 0) throw std::runtime_error("no training windows");
  if (params.dropped_features.empty()) return train_all_columns(type, data, class_count, params);
  std::vector<int> kept;
  for (int j = 0; j < data.feature_count; ++j) {
    if (std::find(params.dropped_features.begin(), params.dropped_features.end(), j) == params.dropped_features.end()) {
      kept.push_back(j);
    }
  }
  if (kept.empty()) throw std::runtime_error("every feature dropped");
  auto inner = train_all_columns(type, KeptColumnsModel::reduce(data, kept), class_count, params);
  return std::make_unique<KeptColumnsModel>(std::move(inner), std::move(kept), data.feature_count);
}

}  // namespace kinema::training
