// Tests of the feed-element registry (src/propulsion/element_registry_internal.h): every kind's
// name and key table are the model file's, every kind's sweep steps agree with its own transfer
// matrix (two independent algorithms in one file), and a kind defined here, in the test file,
// is complete by the registry's check and works through the same pieces (docs/propulsion.md,
// "Adding a feed element").
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <string>
#include <variant>
#include <vector>

#include "lvstab/core/numeric.h"
#include "lvstab/io/model_keys.h"
#include "propulsion/element_registry_internal.h"

namespace lvstab::propulsion::detail {

// A test-only kind: a pure series resistance (an orifice), p_out = p_in - R q_in. It is
// written exactly as a kind of the library would be (one header + one source there), with
// every piece ElementKindFor asks for; only its registration (an alternative of Element,
// feed_system.h) is missing, which a library kind adds.
struct OrificeElement {
  double resistance = 0.0;  ///< R, Pa s/m^3 (>= 0)
};

template <>
struct ElementKind<OrificeElement> : KindDefaults {
  static constexpr std::string_view kName = "orifice";
  static constexpr std::string_view kKeys = "propulsion.orifice";

  static Coefficients prepare(OrificeElement& element, const PrepareContext& /*context*/,
                              const std::string& w) {
    requireNonNegative(element.resistance, w + ".resistance");
    Coefficients k;
    k.c[0] = element.resistance;
    return k;
  }
  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e,
                       Complex /*s*/) {
    w.z = w.z + e.c[0];
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex /*s*/) {
    w.zu = w.zu + e.c[0];
  }
  static Matrix2cd transfer(const SweepElement& e, Complex /*s*/) {
    const Complex zero(0.0, 0.0);
    const Complex one(1.0, 0.0);
    return makeMatrix(one, Complex(-e.c[0], 0.0), zero, one);
  }
  // A resistance carries no order-s pressure: nothing at leading order.
  static void leadingOrder(LeadingOrderBuilder& /*b*/, const OrificeElement& /*element*/,
                           const DuctMotion& /*motion*/) {}
  static void stateSpace(StateStation& st, const OrificeElement& element,
                         const DuctMotion& /*motion*/, const std::string& tag) {
    st.series(element.resistance, 0.0, "the orifice " + tag);
  }
  static std::optional<OrificeElement> read(const io::NodeView& e, const ReadContext& /*context*/) {
    return OrificeElement{e.numberOr("resistance", 0.0, io::Check::kNonNegative)};
  }
};

static_assert(ElementKindFor<OrificeElement>, "the test-only kind is complete");
static_assert(everyKindComplete(std::type_identity<std::variant<LineElement, OrificeElement>>{}),
              "a registry with the test-only kind is complete");

namespace {

// Sweep steps and transfer matrix are computed by different formulas (impedance recursions
// vs the 2 x 2 matrix, cosh / sinh(w)/w vs tanh(w)/w and sech(w) for the distributed line):
// they agree to round-off relative to the impedance's size.
constexpr double kSweepVsTransferRelative = 1e-11;

// A load downstream and a source upstream of the element, of a feed line's size (Pa s/m^3).
const Complex kLoadImpedance(3.0e6, -1.2e6);
const Complex kSourceImpedance(2.0e5, 4.0e4);

// The impedance the backward step sees at the inlet and the forward step at the outlet, from
// the transfer matrix: p_out = T11 p_in + T12 q_in, q_out = T21 p_in + T22 q_in.
Complex inletImpedance(const Matrix2cd& t, Complex z_load) {
  return (z_load * t(1, 1) - t(0, 1)) / (t(0, 0) - z_load * t(1, 0));
}
Complex outletSourceImpedance(const Matrix2cd& t, Complex z_source) {
  return (t(0, 0) * z_source - t(0, 1)) / (t(1, 1) - t(1, 0) * z_source);
}

template <class T>
void expectStepsMatchTransfer(T element, const std::vector<Complex>& points) {
  using K = ElementKind<T>;
  const Coefficients k = K::prepare(element, PrepareContext{1141.0, 60.0}, "element");
  const DuctMotion fixed;  // the duct does not move: the sources stay 0
  for (const Complex s : points) {
    Matrix2cd table = Matrix2cd::Identity();
    if constexpr (K::kTabulated) table = K::tabulatedTransfer(element, s, "element", 0);
    const SweepElement e{0, k.count, k.c, fixed, table, 0, 0.0};
    const Matrix2cd t = K::transfer(e, s);

    Downstream down{kLoadImpedance, ColumnBlock{0}};
    Downstream down_pin{};
    K::backward(down, down_pin, e, s);
    const Complex z_in = inletImpedance(t, kLoadImpedance);
    EXPECT_LE(std::abs(down.z - z_in), kSweepVsTransferRelative * std::abs(z_in))
        << K::kName << " backward at s = " << s;

    Upstream up{kSourceImpedance, ColumnBlock{0}};
    Upstream up_pin{};
    K::forward(up, up_pin, e, s);
    const Complex z_out = outletSourceImpedance(t, kSourceImpedance);
    EXPECT_LE(std::abs(up.zu - z_out), kSweepVsTransferRelative * std::abs(z_out))
        << K::kName << " forward at s = " << s;
  }
}

const std::vector<Complex> kAnywhere = {Complex(0.0, kTwoPi * 13.0), Complex(-2.0, 80.0),
                                        Complex(3.0, kTwoPi * 45.0)};
const std::vector<Complex> kOnTheAxis = {Complex(0.0, kTwoPi * 13.0), Complex(0.0, -kTwoPi * 27.5)};

TEST(ElementRegistry, NamesAndKeyTablesAreTheModelFiles) {
  const std::vector<std::string> choices = io::modelChoices("propulsion.element", "type");
  ASSERT_EQ(choices.size(), kElementKinds);
  for (std::size_t i = 0; i < kElementKinds; ++i) {
    EXPECT_EQ(choices[i], kElementKindNames[i]) << "variant order of Element = the type choices";
    const std::vector<std::string> keys = io::modelKeys(kElementKindKeys[i]);
    EXPECT_NE(std::find(keys.begin(), keys.end(), "type"), keys.end()) << kElementKindKeys[i];
  }
}

TEST(ElementRegistry, TypeNameIsTheKindsName) {
  const std::vector<Element> one_of_each = {LineElement{},       DistributedLineElement{},
                                            ComplianceElement{}, AccumulatorElement{},
                                            JunctionElement{},   PumpElement{},
                                            MeasuredElement{}};
  ASSERT_EQ(one_of_each.size(), kElementKinds);
  for (std::size_t i = 0; i < kElementKinds; ++i) {
    EXPECT_EQ(one_of_each[i].index(), i);
    EXPECT_EQ(elementTypeName(one_of_each[i]), kElementKindNames[i]);
  }
}

TEST(ElementRegistry, EveryKindsSweepStepsAgreeWithItsTransferMatrix) {
  expectStepsMatchTransfer(LineElement{12.0, 0.05, 1100.0, 2.0e5, 3}, kAnywhere);
  expectStepsMatchTransfer(DistributedLineElement{12.0, 0.05, 1100.0, 2.0e5}, kAnywhere);
  expectStepsMatchTransfer(ComplianceElement{2.0e-8}, kAnywhere);
  expectStepsMatchTransfer(AccumulatorElement{3.0e-7, 5.0e4, 1.0e5}, kAnywhere);
  expectStepsMatchTransfer(JunctionElement{4}, kAnywhere);
  expectStepsMatchTransfer(PumpElement{"pump", 0.04, 1.0e-8, 0.8, 1.0e5, 2.0e3, 0.1}, kAnywhere);
  MeasuredElement table;
  table.source = "in-test table";
  table.frequency_hz = {0.0, 10.0, 20.0, 30.0};
  for (int k = 0; k < 4; ++k) {
    Matrix2cd t;
    t << Complex(1.0, 0.01 * k), Complex(-3.0e4 * k, -1.0e5), Complex(-1.0e-7, -2.0e-8 * k),
        Complex(1.0 - 0.05 * k, 0.0);
    table.transfer.push_back(t);
  }
  expectStepsMatchTransfer(table, kOnTheAxis);
  // The kind defined in this file passes the same check.
  expectStepsMatchTransfer(OrificeElement{4.0e5}, kAnywhere);
}

// The test-only kind's validation names its field as the library's kinds do.
TEST(ElementRegistry, TestOnlyKindValidatesWithItsFieldPath) {
  OrificeElement bad{-1.0};
  EXPECT_THROW(
      {
        try {
          (void)ElementKind<OrificeElement>::prepare(bad, PrepareContext{1000.0, 60.0},
                                                     "propulsion.feedline[2] (orifice)");
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(),
                       "propulsion.feedline[2] (orifice).resistance: expected a number >= 0, "
                       "found -1");
          throw;
        }
      },
      InputError);
}

// The test-only kind's state-space piece written into a descriptor network: p_out = p_in - R q.
TEST(ElementRegistry, TestOnlyKindWritesItsStateSpacePiece) {
  DescriptorNetwork net(4, 1);
  const Eigen::Index flow = net.newVariable("flow in");
  Expr q = net.variable(flow);
  Expr p = net.zero();
  const KinematicsTerms terms;
  struct NoPump final : StateStation {
    using StateStation::StateStation;
    int pumpInlet(const Expr& /*p_pin*/, const Expr& /*q_pin*/) override { return 0; }
  } station(net, q, p, 1000.0, terms);
  ElementKind<OrificeElement>::stateSpace(station, OrificeElement{4.0e5}, DuctMotion{}, "o");
  EXPECT_EQ(p.w(flow), -4.0e5);
  EXPECT_TRUE(p.wd.isZero(0.0));
  EXPECT_EQ(q.w(flow), 1.0);
}

}  // namespace
}  // namespace lvstab::propulsion::detail
