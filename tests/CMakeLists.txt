# All GoogleTest suites (tests/*_test.cpp) build into one binary; ctest sees every test case,
# each with one or two of the labels of tests/README.md: unit, dataset, app, soak.
include(GoogleTest)
file(GLOB OCSLAM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ocslam_tests ${OCSLAM_TEST_SOURCES})
target_link_libraries(ocslam_tests PRIVATE ocslam::ocslam GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json Ceres::ceres)
target_compile_definitions(ocslam_tests PRIVATE
  OCSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCSLAM_DATASETS_DEFAULT="${OCSLAM_DATASETS}"
  OCSLAM_BIN_DIR="${PROJECT_BINARY_DIR}/apps"
  OCSLAM_BUILD_DIR="${PROJECT_BINARY_DIR}")
# The app-level tests run the executables, so build them first.
if(OCSLAM_APPS)
  add_dependencies(ocslam_tests ${OCSLAM_APPS})
endif()

# The tiers, as GoogleTest filter patterns (ctest test names are the gtest names). Each test
# case is discovered exactly once: the lists below are disjoint, and `unit` is everything the
# lists leave out. A new test that runs an executable, reads $OCSLAM_DATASETS or runs for long
# belongs in one of them.
# soak: long runs.
set(OCSLAM_SOAK_TESTS
  "Invariants/EveryEstimator.HundredThousandStepRunStaysHealthy/*")
# dataset: needs the real datasets under $OCSLAM_DATASETS (skipped when they are absent).
set(OCSLAM_DATASET_TESTS
  "DataAssociationReplay.VictoriaParkRawFirst300Frames"
  "VictoriaParkGraphLoader.GoldenCountsOnTheShippedFile"
  "VictoriaParkGraphLoader.SqrtInformationCopyGivesTheSameProblem"
  "VictoriaParkGraphLoader.MaxPosesTruncatesTheChain"
  "MrclamLoader.GoldenCountsOnEveryRobot"
  "MrclamLoader.Mrclam7Robot1AgreesWithVicon"
  "MrclamLoader.MaxPosesTruncates"
  "MrclamLoader.Mrclam7OdometryScaleLeaveOneOut"
  "MrclamLoader.Mrclam7ResectedStartAgreesWithVicon"
  "MrclamLoader.Mrclam1SurveyHasSubjects11And17Swapped"
  "MrclamNoiseFit.Mrclam7LeaveOneOut"
  "FailedRuns.FejAndOcEkfOnMrclam7AreCaughtAndReportedNotAveraged"
  "Robots/MrclamEveryEstimator.*"
  "VictoriaParkRawLoader.GoldenCountsOnTheShippedFiles"
  "VictoriaParkRawLoader.FrameAveragedControlsReproduceTheSampledDeadReckoning"
  "MapVictoriaPark.*"
  "IsamLikeVictoriaPark.*"
  "G2oRoundTrip.*"
  "OptimizedPaths/EveryConstantSizeEstimator.EveryStepMatchesTheDenseTextbookStepOnVictoriaPark/*"
  "OptimizedPaths.StdEkfMatchesADenseTextbookEkfOnVictoriaPark")
# app: runs the executables of apps/ (and the plot scripts).
set(OCSLAM_APP_TESTS
  "Cli.*"
  "ValueRangeEdges.*"
  "ReplayApp.*"
  "MonteCarloApp.*"
  "ObservabilityApp.*"
  "OcslamMapApp.*"
  "MrclamNoiseApp.ReplayAndMapJsonCarryTheNoiseUsed"
  "SimulatorApp.*"
  "ConvertApp.*"
  "BearingOnlyMonteCarlo.AppRunsTheTable2Scenario"
  "BearingOnlyMonteCarlo.AppRunsTheTable2LowNoiseScenarioWithPredictedSigmas"
  "Formats/Corpus.EveryMalformedCaseExitsTwoNamingFileLineAndWhatWasExpected/*"
  "Formats/Corpus.LegitimateVariantsLoad/*"
  "Formats/Corpus.ALineOfSeveralMegabytesIsRejected/*"
  "FormatDetection.UndetectableInputsNameThePathAndWhatWasExpected"
  "ShardedMonteCarlo.*"
  "PairedCompareApp.*"
  "PerRunCpuTime.*"
  "TumTrajectory.ReplayWritesTumAndPose2dThatReadBack"
  "ResultTable.AppReadsReplayAndMonteCarloResultsAndReportsBadFiles"
  "Plots.*"
  "Interrupt.SigintStopsAMonteCarloStudyAndLeavesNoFile"
  "Interrupt.SigtermStopsAMonteCarloStudyAndLeavesNoFile"
  "Interrupt.ASignalDuringThePlotsKeepsTheResultsAndStopsTheScript"
  "HostileApps.*"
  "CustomEstimator.*"
  "Determinism.ReplayGivesByteIdenticalJsonAndCsvAcrossRuns"
  "Determinism.MonteCarloCurvesAreByteIdenticalForAnySeedRepeatAndThreadCount")
# app and dataset: runs an executable on a real dataset.
set(OCSLAM_APP_DATASET_TESTS
  "RealDatasetReplay.*"
  "MrclamNoiseApp.RealFoldersRecordTheNoiseInTheJson"
  "ConvertAppDataset.*"
  "Determinism.ReplayOfARealDatasetExcerptIsRepeatable"
  "Report.*"
  "ReportTool.*")

function(ocslam_discover_tier tier label filter)
  gtest_discover_tests(ocslam_tests TEST_FILTER "${filter}" TEST_LIST ocslam_${tier}_tests
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} TIMEOUT 600)
endfunction()
list(JOIN OCSLAM_SOAK_TESTS ":" soak)
list(JOIN OCSLAM_DATASET_TESTS ":" dataset)
list(JOIN OCSLAM_APP_TESTS ":" app)
list(JOIN OCSLAM_APP_DATASET_TESTS ":" app_dataset)
ocslam_discover_tier(soak soak "${soak}")
ocslam_discover_tier(dataset dataset "${dataset}")
ocslam_discover_tier(app app "${app}")
ocslam_discover_tier(app_dataset app "${app_dataset}")
ocslam_discover_tier(unit unit "-${soak}:${dataset}:${app}:${app_dataset}")
# The PROPERTIES of gtest_discover_tests cannot carry a list, so the second label of the
# app-and-dataset tests is set by a ctest include file read after the discovered tests'.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ocslam_tests_labels.cmake
     "if(ocslam_app_dataset_tests)\n"
     "  set_tests_properties(\${ocslam_app_dataset_tests} PROPERTIES LABELS \"app;dataset\")\n"
     "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/ocslam_tests_labels.cmake)

# The report package's pytest tests (tests/python): every claim rule and the paired statistics
# on fabricated data (unit), and the cross-checks that run ocslam-table or read the committed
# reports (app). tests/python/run-pytest.sh picks a python3 that has pytest.
add_test(NAME Pytest.ReportPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run-pytest.sh -m "not app")
add_test(NAME Pytest.ReportCrossChecks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run-pytest.sh -m app)
set_tests_properties(Pytest.ReportPackage PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "OCSLAM_BUILD=${PROJECT_BINARY_DIR}")
set_tests_properties(Pytest.ReportCrossChecks PROPERTIES LABELS app TIMEOUT 300
                     ENVIRONMENT "OCSLAM_BUILD=${PROJECT_BINARY_DIR}")

# Every test case that runs an app or reads the datasets is in a tier list above that fits it
# (tests/README.md); tests/check_tiers.py reads the test sources and this file.
find_program(OCSLAM_PYTHON3 NAMES python3)
if(OCSLAM_PYTHON3)
  add_test(NAME TierCheck.EveryAppAndDatasetTestHasAFittingTier
           COMMAND ${OCSLAM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_tiers.py
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(TierCheck.EveryAppAndDatasetTestHasAFittingTier PROPERTIES LABELS unit
                       TIMEOUT 60)
endif()
