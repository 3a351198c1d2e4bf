# classifiers/training/: host-side training of activity models with OpenCV's
# ml module, the model file, and its export to C++ constant data. Not part of
# the core (it uses the heap, exceptions and OpenCV).
find_package(OpenCV REQUIRED COMPONENTS core ml)
add_library(activity_training STATIC activity_model_file.cpp activity_trainer.cpp)
add_library(kinema::activity_training ALIAS activity_training)
target_compile_options(activity_training PRIVATE ${KINEMA_WARNINGS})
target_include_directories(activity_training PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_include_directories(activity_training SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(activity_training PUBLIC classifiers features engine opencv_core opencv_ml)
