#pragma once
// The paper's own figures (Gao, Rabindran, Mohareri): Table I (ATE, RPE) and Table II
// (table DICE), which the demo and the run report set ours beside.
namespace orslam::report {

constexpr double kPaperAteMm = 11.4, kPaperAteStdMm = 1.9;
constexpr double kPaperRpeDegS = 1.53, kPaperRpeStdDegS = 0.48;
constexpr double kPaperDiceNetwork = 0.814, kPaperDiceSlam = 0.858, kPaperDiceFused = 0.902;

}  // namespace orslam::report
