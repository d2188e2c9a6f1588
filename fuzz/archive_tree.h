// fuzz/archive_tree.h — a LibTorch archive (an infobot checkpoint) as a tree of entries that can be
// edited and written back as a valid archive: the structured mode of fuzz/checkpoint_fuzz.cpp and
// the damaged-checkpoint tests (tests/agents/checkpoint_test.cpp) build their inputs with it.
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "agents/pch.h"

namespace infobot::fuzz {

// One entry: a sub-archive, a tensor, or another value (the metadata string).
struct Node {
  std::string key;
  enum Kind { kArchive, kTensor, kValue } kind = kValue;
  torch::Tensor tensor;
  c10::IValue value;
  std::vector<Node> children;
};

inline std::vector<Node> ReadTree(torch::serialize::InputArchive& in) {
  std::vector<Node> nodes;
  for (const std::string& key : in.keys()) {
    if (key == "training") continue;  // every module's own flag, not an entry
    Node n;
    n.key = key;
    torch::serialize::InputArchive sub;
    if (in.try_read(key, sub)) {
      n.kind = Node::kArchive;
      n.children = ReadTree(sub);
    } else if (in.try_read(key, n.tensor)) {
      n.kind = Node::kTensor;
    } else {
      in.read(key, n.value);
    }
    nodes.push_back(std::move(n));
  }
  return nodes;
}

inline std::vector<Node> ReadTreeFile(const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  return ReadTree(archive);
}

inline void WriteTree(torch::serialize::OutputArchive& out, const std::vector<Node>& nodes) {
  for (const Node& n : nodes) {
    if (n.kind == Node::kArchive) {
      torch::serialize::OutputArchive sub;
      WriteTree(sub, n.children);
      out.write(n.key, sub);
    } else if (n.kind == Node::kTensor) {
      out.write(n.key, n.tensor);
    } else {
      out.write(n.key, n.value);
    }
  }
}

// The archive's file bytes.
inline std::string TreeBytes(const std::vector<Node>& nodes) {
  torch::serialize::OutputArchive out;
  WriteTree(out, nodes);
  std::ostringstream bytes;
  out.save_to(bytes);
  return bytes.str();
}

// Every entry, depth first, as (its list, its index) so that it can be replaced or erased.
inline void Flatten(std::vector<Node>& nodes, std::vector<std::pair<std::vector<Node>*, size_t>>* out) {
  for (size_t i = 0; i < nodes.size(); ++i) {
    out->push_back({&nodes, i});
    if (nodes[i].kind == Node::kArchive) Flatten(nodes[i].children, out);
  }
}

// The entry reached through `keys`, one per archive level ({"optimizer", "param_groups",
// "param_groups/0", "options", "lr"}: LibTorch's own keys may hold '/'), or nullptr.
inline Node* FindNode(std::vector<Node>& nodes, const std::vector<std::string>& keys, size_t depth = 0) {
  for (Node& n : nodes)
    if (n.key == keys[depth]) return depth + 1 == keys.size() ? &n : FindNode(n.children, keys, depth + 1);
  return nullptr;
}

}  // namespace infobot::fuzz
