#pragma once
// Where uploaded grammars and libraries live, independent of the storage technology. A resource is
// parsed and validated once on upload (or on load at start) and kept immutable in memory, so an
// evaluation only takes a shared_ptr. The server implements this over SQLite (server/store); the
// in-memory index below is the part every implementation shares, and a store of its own for tests.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/handler.hpp"
#include "engine/core/expected.hpp"

namespace mpseq::api {

enum class ResourceKind { grammar, library };
const char* to_string(ResourceKind kind);  // "grammar", "library"
const char* collection_path(ResourceKind kind);  // "/v1/grammars", "/v1/libraries"

struct StoredResource {
  ResourceKind kind = ResourceKind::grammar;
  std::string id;         // SHA-256 (hex) of `canonical`
  std::string name;       // may be empty
  std::string canonical;  // the canonical JSON text, without "id"
  std::int64_t sequence = 0;  // creation order, the listing cursor; set by the store
  std::string created;        // RFC 3339 UTC; set by the store
  std::shared_ptr<const grammar::Grammar> grammar;     // kind == grammar
  std::shared_ptr<const primitives::Library> library;  // kind == library
};
using StoredResourcePtr = std::shared_ptr<const StoredResource>;

struct PutOutcome {
  StoredResourcePtr resource;
  bool created = false;  // false: the same content was there already (idempotent upload)
};

struct ResourcePage {
  std::vector<StoredResourcePtr> items;
  std::optional<std::int64_t> next;  // cursor of the next page
};

class ResourceStore : public Catalog {
 public:
  // Stores a prepared resource (id, name, canonical and model set). Uploading existing content
  // is not an error: it answers the stored one and makes it the newest upload of its name.
  virtual Expected<PutOutcome> put(StoredResource resource) = 0;
  // By id, else by name (the newest upload with that name).
  virtual StoredResourcePtr find(ResourceKind kind, std::string_view id_or_name) const = 0;
  // In creation order, after the cursor `after` (0: from the start).
  virtual ResourcePage list(ResourceKind kind, std::int64_t after, std::size_t limit) const = 0;
  // True when something was deleted.
  virtual Expected<bool> remove(ResourceKind kind, std::string_view id) = 0;
  virtual std::size_t count(ResourceKind kind) const = 0;
  // Whether the store answers now (/readyz); an embedded store always does.
  virtual Expected<void> check() const { return {}; }

  // Finished sequence responses, by their id.
  virtual Expected<void> put_sequence(const std::string& id, const std::string& body) = 0;
  // Nothing when there is no such result; an error when the store cannot tell now.
  virtual Expected<std::optional<std::string>> sequence(std::string_view id) const = 0;
  virtual Expected<bool> remove_sequence(std::string_view id) = 0;

  // find, and when it finds nothing, check: a store that cannot be asked does not know it is absent.
  Expected<std::shared_ptr<const grammar::Grammar>> grammar(std::string_view id_or_name) const override;
  Expected<std::shared_ptr<const primitives::Library>> library(std::string_view id_or_name) const override;
};

// The in-memory index: ids, name aliases, creation order. Thread-safe.
class MemoryResourceStore : public ResourceStore {
 public:
  Expected<PutOutcome> put(StoredResource resource) override;
  StoredResourcePtr find(ResourceKind kind, std::string_view id_or_name) const override;
  ResourcePage list(ResourceKind kind, std::int64_t after, std::size_t limit) const override;
  Expected<bool> remove(ResourceKind kind, std::string_view id) override;
  Expected<void> put_sequence(const std::string& id, const std::string& body) override;
  Expected<std::optional<std::string>> sequence(std::string_view id) const override;
  Expected<bool> remove_sequence(std::string_view id) override;
  std::size_t count(ResourceKind kind) const override;

  // For a persistent store: whether `id` is present, and adding a record with its own sequence,
  // created time and upload order (`uploaded`, which decides what a name means) as loaded.
  StoredResourcePtr find_id(ResourceKind kind, std::string_view id) const;
  void insert_loaded(StoredResource resource, std::int64_t uploaded);
  // Marks an existing id as the newest upload of its name.
  void touch(ResourceKind kind, std::string_view id, std::int64_t uploaded);
  std::int64_t next_sequence() const;
  static std::string now_rfc3339();

 private:
  struct Entry {
    StoredResourcePtr resource;
    std::int64_t uploaded = 0;
  };
  struct Collection {
    std::map<std::string, Entry, std::less<>> by_id;
    std::map<std::int64_t, std::string> by_sequence;
    std::map<std::string, std::string, std::less<>> alias;  // name -> id of the newest upload
  };
  Collection& collection(ResourceKind kind) { return kind == ResourceKind::grammar ? grammars_ : libraries_; }
  const Collection& collection(ResourceKind kind) const {
    return kind == ResourceKind::grammar ? grammars_ : libraries_;
  }
  void recompute_alias(Collection& c, const std::string& name);

  mutable std::mutex mutex_;
  Collection grammars_;
  Collection libraries_;
  std::int64_t counter_ = 0;
  std::map<std::string, std::string, std::less<>> sequences_;
};

}  // namespace mpseq::api
