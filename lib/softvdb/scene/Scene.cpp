#include "softvdb/scene/Scene.h"

#include "softvdb/core/Error.h"

namespace softvdb {

const std::vector<Key>& Scene::keysOfFrame(int number) const
{
    if (!animated()) return keys;
    for (const Frame& frame : frames) {
        if (frame.number == number) return frame.keys;
    }
    throw InputError(source + ": has no frame " + std::to_string(number) + " (frames "
                     + std::to_string(frames.front().number) + " to " + std::to_string(frames.back().number) + ")");
}

const Camera& Scene::cameraOfFrame(int number) const
{
    if (!animated()) return camera;
    for (const Frame& frame : frames) {
        if (frame.number == number) return frame.camera ? *frame.camera : camera;
    }
    keysOfFrame(number); // throws the missing frame's error
    return camera;
}

std::vector<int> Scene::frameNumbers() const
{
    if (!animated()) return {0};
    std::vector<int> numbers;
    numbers.reserve(frames.size());
    for (const Frame& frame : frames) numbers.push_back(frame.number);
    return numbers;
}

} // namespace softvdb
