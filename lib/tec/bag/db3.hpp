#pragma once
// rosbag2's sqlite3 storage (rosbag2_storage_default_plugins, Foxy to Humble): the tables
// topics(id, name, type, serialization_format) and messages(topic_id, timestamp, data), read
// through a read-only connection.
#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "tec/bag/cdr.hpp"
#include "tec/bag/mcap.hpp"

namespace tec::bag::detail {

class Db3 {
 public:
  explicit Db3(const std::string& path) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    db_.reset(db);  // closed however this ends, also when it throws
    if (rc != SQLITE_OK) throw Damaged(error());
    // topics and messages must be tables: a VIEW there (a recursive one runs for ever, with
    // temporary files growing) is refused, and the queries may read nothing else.
    {
      const Statement m = prepare("SELECT name, type FROM sqlite_master WHERE name IN ('topics', 'messages')");
      int tables = 0;
      while (step(m.get())) {
        if (text(m.get(), 1) != "table") throw Damaged("'" + text(m.get(), 0) + "' is a " + text(m.get(), 1) + ", not a table");
        ++tables;
      }
      if (tables != 2) throw Damaged("no topics and messages tables: not a rosbag2 sqlite3 file");
    }
    sqlite3_set_authorizer(db_.get(), authorize, nullptr);
    const Statement s = prepare("SELECT id, name, type, serialization_format FROM topics");
    while (step(s.get())) topics[sqlite3_column_int64(s.get(), 0)] = {text(s.get(), 1), text(s.get(), 2), text(s.get(), 3)};
  }

  std::map<std::int64_t, Channel> topics;

  template <typename F>
  void each(F&& visit) {
    const Statement s = prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
    std::string data;
    while (step(s.get())) {
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      const auto it = topics.find(id);
      if (it == topics.end()) throw Damaged("a message of topic id " + std::to_string(id) + ", which is not in the topics table");
      const auto* p = static_cast<const char*>(sqlite3_column_blob(s.get(), 2));
      data.assign(p ? p : "", std::size_t(sqlite3_column_bytes(s.get(), 2)));
      visit(it->second, std::int64_t(sqlite3_column_int64(s.get(), 1)), data);
    }
  }

 private:
  struct Close {
    void operator()(sqlite3* db) const { sqlite3_close(db); }
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  using Statement = std::unique_ptr<sqlite3_stmt, Close>;

  // Reading the two tables, and nothing else (no view, no recursive query, no other table).
  static int authorize(void*, int action, const char* a, const char*, const char*, const char*) {
    if (action == SQLITE_SELECT) return SQLITE_OK;
    if (action == SQLITE_READ && a && (std::string(a) == "topics" || std::string(a) == "messages")) return SQLITE_OK;
    return SQLITE_DENY;
  }
  std::string error() const {
    return std::string("not a readable rosbag2 sqlite3 file: ") + (db_ ? sqlite3_errmsg(db_.get()) : "cannot open");
  }
  Statement prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql, -1, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      throw Damaged(error());
    }
    return Statement(s);
  }
  bool step(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Damaged(error());
  }
  static std::string text(sqlite3_stmt* s, int col) {
    const unsigned char* t = sqlite3_column_text(s, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::unique_ptr<sqlite3, Close> db_;
};

}  // namespace tec::bag::detail
