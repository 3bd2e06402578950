// The operator contract's pieces in core: InputPtr (shared or borrowed inputs) and the errors
// Operator raises (class name, parameter name).

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <voxnav/core/grid_operator.h>
#include <voxnav/core/operator.h>

using namespace voxnav;

namespace {

/// The smallest operator: one parameter, one input.
class Doubler : public Operator {
 public:
  void setInput(std::shared_ptr<const int> v) { input_.share(std::move(v)); }
  void setInput(const int& v) { input_.borrow(v); }
  void setInput(const int&& v) = delete;
  void setFactor(double f) { factor_ = f; }
  void validate() const {
    if (!input_) fail("no input; call setInput() first");
    if (!(factor_ > 0.0)) badParameter("factor", "must be > 0, got " + number(factor_));
  }
  void compute(double& out) const {
    validate();
    out = factor_ * *input_;
  }
  [[nodiscard]] const char* className() const override { return "Doubler"; }

 private:
  InputPtr<int> input_;
  double factor_ = 2.0;
};

template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(InputPtr, SharesOrBorrows) {
  InputPtr<int> p;
  EXPECT_FALSE(p);
  auto owned = std::make_shared<const int>(7);
  p.share(owned);
  EXPECT_TRUE(p);
  EXPECT_TRUE(p.owned());
  EXPECT_EQ(*p, 7);
  EXPECT_EQ(owned.use_count(), 2);
  const int local = 9;
  p.borrow(local);
  EXPECT_FALSE(p.owned());
  EXPECT_EQ(p.get(), &local);
  EXPECT_EQ(owned.use_count(), 1);  // the share is given up
  p.share(nullptr);
  EXPECT_FALSE(p);
  p.borrow(local);
  p.reset();
  EXPECT_FALSE(p);
}

TEST(InputPtr, ASharedInputOutlivesTheCallersPointer) {
  InputPtr<int> p;
  {
    auto owned = std::make_shared<const int>(3);
    p.share(owned);
  }
  EXPECT_EQ(*p, 3);
}

TEST(Operator, ErrorsNameTheClassAndTheParameter) {
  Doubler d;
  double out = 0.0;
  EXPECT_EQ(messageOf([&] { d.compute(out); }), "Doubler: no input; call setInput() first");
  EXPECT_THROW(d.compute(out), std::logic_error);
  const int two = 2;
  d.setInput(two);
  d.setFactor(-1.5);
  EXPECT_EQ(messageOf([&] { d.compute(out); }), "Doubler: parameter 'factor' must be > 0, got -1.5");
  EXPECT_THROW(d.compute(out), std::invalid_argument);
  d.setFactor(3.0);
  d.compute(out);
  EXPECT_DOUBLE_EQ(out, 6.0);
}

namespace {
class GridEcho : public GridOperator {
 public:
  const VoxelModel& run() {
    validateInput();
    return resolveInput();
  }
  [[nodiscard]] const char* className() const override { return "GridEcho"; }
};
}  // namespace

/// Whether op.setInputGrid(g) compiles for an argument of type G.
template <class Op, class G, class = void>
struct AcceptsGrid : std::false_type {};
template <class Op, class G>
struct AcceptsGrid<Op, G, std::void_t<decltype(std::declval<Op&>().setInputGrid(std::declval<G>()))>> : std::true_type {};

// A temporary cannot be borrowed (the const T&& overload is deleted); lvalues and shared pointers bind.
static_assert(!AcceptsGrid<GridEcho, VoxelModel>::value);
static_assert(AcceptsGrid<GridEcho, const VoxelModel&>::value);
static_assert(AcceptsGrid<GridEcho, VoxelModel&>::value);
static_assert(AcceptsGrid<GridEcho, std::shared_ptr<VoxelModel>>::value);

TEST(GridOperator, TakesAGridSharedOrBorrowedOrACloudVoxelizedAtComputeTime) {
  GridEcho op;
  EXPECT_EQ(messageOf([&] { (void)op.run(); }), "GridEcho: no input grid; call setInputGrid() or setInputCloud() first");
  VoxelModel grid(GridGeometry({2, 2, 2}, {0, 0, 0}, 0.5), kAir);
  op.setInputGrid(grid, ClassScheme::Carved);
  EXPECT_EQ(&op.run(), &grid);
  EXPECT_EQ(op.classScheme(), ClassScheme::Carved);
  const PointSet points{Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(1.1f, 0.1f, 0.1f)};
  op.setInputCloud(points, 0.0);
  EXPECT_EQ(messageOf([&] { (void)op.run(); }), "GridEcho: parameter 'voxelSize' (of setInputCloud) must be > 0 m, got 0");
  op.setInputCloud(points, 0.5);
  EXPECT_EQ(op.classScheme(), ClassScheme::Model);
  const VoxelModel& voxelized = op.run();
  EXPECT_DOUBLE_EQ(voxelized.geometry().voxelSize, 0.5);
  EXPECT_EQ(voxelized.at(voxelized.geometry().voxelOf({0.1, 0.1, 0.1})), kHard);
}
