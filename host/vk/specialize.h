// specialize.h — a kernel's specialisation constants frozen into its SPIR-V before the driver
// sees it, and the code they switch off deleted (SPIRV-Tools). drt compiles out what a scene
// does not use through specialisation constants (render/features.h); Mesa 22.3's lavapipe
// still turns the whole module into NIR first, which for the render kernel was about 0.6 s of
// every process whatever the scene. Frozen for the Cornell box it is 40 % smaller and its
// pipeline takes 0.16-0.26 s instead of 0.55-0.87, with the same image bit for bit (README
// "Speed").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace drt::vk {

// The module with the constant of SpecId i set to values[i] (a bool to values[i] != 0) and
// made an ordinary constant, folded, and the branches and functions it leaves dead removed.
// Empty when the module is malformed or SPIRV-Tools fails; the caller then specialises
// through Vulkan as before.
std::vector<uint32_t> freeze_specialization(std::span<const uint32_t> spirv,
                                            const std::vector<uint32_t>& values);

// Whether pipelines freeze their constants: yes unless DRT_FREEZE_SPECIALIZATION=0 is in the
// environment (the tests' comparison, and a way to rule the step out).
bool freezing_specialization();

} // namespace drt::vk
