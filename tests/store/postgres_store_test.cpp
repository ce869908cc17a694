// What only the PostgreSQL store has: migrations under an advisory lock, refusal of a newer
// schema, the shared job queue's claims and leases, and an outage (the server stopped and started).
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/resource_handlers.hpp"
#include "api/sequence_handler.hpp"
#include "api/tictactoe_handlers.hpp"
#include "server/store/shared_job_queue.hpp"
#include "store/store_backends.hpp"
#include "support/api/sequence_answer.hpp"

namespace mpseq::testing {
namespace {

using api::ResourceKind;
using namespace std::chrono_literals;

TEST(PostgresStore, ReplicasStartingTogetherMigrateOnce) {
  auto& pg = shared_postgres();
  const auto database = pg.create_database();
  constexpr int kReplicas = 6;
  std::atomic<int> opened{0};
  std::vector<std::thread> replicas;
  for (int i = 0; i < kReplicas; ++i)
    replicas.emplace_back([&] {
      auto store = server::PostgresStore::open(postgres_pool(pg.uri(database), 2), 100);
      if (store)
        ++opened;
      else
        ADD_FAILURE() << store.error().message;
    });
  for (auto& r : replicas) r.join();
  EXPECT_EQ(opened.load(), kReplicas);
  EXPECT_EQ(pg.query(database, "SELECT string_agg(version::text, ',' ORDER BY version) FROM mpseq_schema"),
            "1,2");
  EXPECT_EQ(pg.query(database,
                     "SELECT count(*) FROM information_schema.tables WHERE table_name IN "
                     "('resources', 'results', 'jobs')"),
            "3");
}

TEST(PostgresStore, ANewerSchemaIsRefusedWithAClearError) {
  auto& pg = shared_postgres();
  const auto database = pg.create_database();
  ASSERT_TRUE(server::PostgresStore::open(postgres_pool(pg.uri(database)), 100));
  pg.query(database, "INSERT INTO mpseq_schema (version) VALUES (" +
                         std::to_string(server::kPostgresSchemaVersion + 1) + ")");
  auto refused = server::PostgresStore::open(postgres_pool(pg.uri(database)), 100);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::internal);  // not "unavailable": waiting would not help
  EXPECT_NE(refused.error().message.find("newer"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find(std::to_string(server::kPostgresSchemaVersion + 1)),
            std::string::npos);
}

TEST(PostgresStore, AnUnreachableDatabaseIsUnavailableNotAnInternalError) {
  auto opened =
      server::PostgresStore::open(postgres_pool("postgresql://mpseq@/none?host=/nonexistent-dir"), 100);
  ASSERT_FALSE(opened);
  EXPECT_EQ(opened.error().code, ErrorCode::unavailable) << opened.error().message;
}

class SharedJobs : public ::testing::Test {
 protected:
  std::string database = shared_postgres().create_database();
  std::shared_ptr<server::PostgresPool> pool = postgres_pool(shared_postgres().uri(database));
  bool migrated = server::migrate_postgres(*pool).has_value();
  server::SharedJobQueue a{pool};
  server::SharedJobQueue b{postgres_pool(shared_postgres().uri(database))};
};

TEST_F(SharedJobs, EachJobIsClaimedByOneReplicaOnly) {
  ASSERT_TRUE(migrated);
  constexpr int kJobs = 40;
  for (int i = 0; i < kJobs; ++i) ASSERT_TRUE(a.enqueue("j" + std::to_string(i), "sequence", "{}"));
  std::atomic<int> claimed{0};
  std::vector<std::string> seen[4];
  std::vector<std::thread> workers;
  for (int w = 0; w < 4; ++w)
    workers.emplace_back([&, w] {
      auto& queue = w % 2 ? a : b;
      while (true) {
        auto job = queue.claim("w" + std::to_string(w), 10s);
        ASSERT_TRUE(job) << job.error().message;
        if (!*job) return;
        ++claimed;
        seen[w].push_back((*job)->id);
        EXPECT_FALSE((*job)->takeover);
      }
    });
  for (auto& t : workers) t.join();
  EXPECT_EQ(claimed.load(), kJobs);
  std::set<std::string> all;
  for (const auto& s : seen) all.insert(s.begin(), s.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kJobs));  // none twice
  auto depth = a.depth();
  ASSERT_TRUE(depth);
  EXPECT_EQ(*depth, static_cast<std::size_t>(kJobs));  // claimed, still running
}

TEST_F(SharedJobs, AnExpiredLeaseIsTakenOverAndOnlyTheNewHolderCompletes) {
  ASSERT_TRUE(migrated);
  ASSERT_TRUE(a.enqueue("j", "induction", R"({"x":1})"));
  auto first = a.claim("dead", 300ms);
  ASSERT_TRUE(first && *first);
  EXPECT_EQ((*first)->request, R"({"x":1})");
  EXPECT_EQ((*first)->kind, "induction");
  auto early = b.claim("alive", 10s);
  ASSERT_TRUE(early);
  EXPECT_FALSE(*early);  // the lease still holds
  std::this_thread::sleep_for(400ms);
  auto second = b.claim("alive", 10s);
  ASSERT_TRUE(second && *second);
  EXPECT_EQ((*second)->id, "j");
  EXPECT_TRUE((*second)->takeover);
  auto lost = a.renew("j", "dead", 300ms, 5, std::nullopt);
  ASSERT_TRUE(lost);
  EXPECT_FALSE(*lost);  // the old holder learns it lost the job
  auto stale = a.complete("j", "dead", "induce-j", R"({"by":"dead"})");
  ASSERT_TRUE(stale);
  EXPECT_FALSE(*stale);
  auto renewed = b.renew("j", "alive", 10s, 7, -3.5);
  ASSERT_TRUE(renewed && *renewed);
  EXPECT_FALSE(**renewed);
  auto status = a.status("j", "induction");
  ASSERT_TRUE(status && *status);
  EXPECT_TRUE((*status)->running);
  EXPECT_EQ((*status)->progress, 7u);
  EXPECT_DOUBLE_EQ(*(*status)->best_score, -3.5);
  EXPECT_FALSE(*a.status("j", "sequence"));  // kinds are apart
  auto done = b.complete("j", "alive", "induce-j", R"({"by":"alive"})");
  ASSERT_TRUE(done);
  EXPECT_TRUE(*done);
  EXPECT_FALSE(*a.status("j", "induction"));
  EXPECT_EQ(shared_postgres().query(database, "SELECT body FROM results WHERE id = 'induce-j'"),
            R"({"by":"alive"})");
  EXPECT_EQ(*a.depth(), 0u);
}

TEST_F(SharedJobs, ACancelThroughAnyReplicaReachesTheHolderAndAGivenBackJobIsClaimedAgain) {
  ASSERT_TRUE(migrated);
  ASSERT_TRUE(a.enqueue("j", "sequence", "{}"));
  ASSERT_TRUE(a.claim("one", 10s).value());
  auto asked = b.cancel("j", "sequence");
  ASSERT_TRUE(asked);
  EXPECT_TRUE(*asked);
  EXPECT_FALSE(*b.cancel("j", "induction"));
  EXPECT_FALSE(*b.cancel("nothing", "sequence"));
  auto renewed = a.renew("j", "one", 10s, 1, std::nullopt);
  ASSERT_TRUE(renewed && *renewed);
  EXPECT_TRUE(**renewed);
  ASSERT_TRUE(a.release("j", "one"));
  auto again = b.claim("two", 10s);
  ASSERT_TRUE(again && *again);
  EXPECT_TRUE((*again)->cancel);  // the cancel stays with the job
}

TEST(PostgresStore, WhileTheDatabaseIsDownWritesAreUnavailableAndKnownModelsStillAnswer) {
  std::string error;
  auto pg = PostgresServer::start_new(error);  // its own server: this test stops it
  ASSERT_TRUE(pg) << error;
  const auto database = pg->create_database();
  auto opened = server::PostgresStore::open(postgres_pool(pg->uri(database)), 100);
  ASSERT_TRUE(opened) << opened.error().message;
  auto& store = **opened;
  auto put = store.put(grammar_named("kept", "k"));
  ASSERT_TRUE(put);
  ASSERT_TRUE(store.find(ResourceKind::grammar, "kept"));

  ASSERT_TRUE(pg->stop());
  auto refused = store.put(grammar_named("new", "n"));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::unavailable) << refused.error().message;
  EXPECT_FALSE(store.check());
  auto result = store.sequence("r");
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::unavailable);
  // The model this replica has parsed answers by id and by name.
  auto by_name = store.find(ResourceKind::grammar, "kept");
  ASSERT_TRUE(by_name);
  EXPECT_EQ(by_name->id, put->resource->id);
  ASSERT_TRUE(by_name->grammar);
  // Over HTTP: the known model is served, while a name this replica never loaded and a listing, which
  // only the database can answer, are 503 + Retry-After, never a 404 or a partial page.
  const auto get = [&](const std::string& id) {
    api::Request request;
    request.params["id"] = id;
    return api::handle_get(store, ResourceKind::grammar, request);
  };
  const auto retry_after = [](const api::Response& r) {
    for (const auto& [name, value] : r.headers)
      if (name == "Retry-After") return true;
    return false;
  };
  EXPECT_EQ(get("kept").status, 200);
  const auto unknown = get("never-loaded-here");
  EXPECT_EQ(unknown.status, 503) << unknown.body;
  EXPECT_TRUE(retry_after(unknown));
  const auto listing = api::handle_list(store, ResourceKind::grammar, api::Request{});
  EXPECT_EQ(listing.status, 503) << listing.body;
  EXPECT_TRUE(retry_after(listing));
  api::Request removal;
  removal.params["id"] = "never-loaded-here";
  EXPECT_EQ(api::handle_delete(store, ResourceKind::grammar, removal).status, 503);
  // Nor can a request that names it be told "no stored grammar" (a 422, final to a client).
  const nlohmann::json naming = {{"grammar", "never-loaded-here"}, {"library", "never-loaded-here"}};
  const api::Context over_store{&store};
  const auto sequence = api::answer_sequence_body(naming, over_store, "r");
  EXPECT_EQ(sequence.status, 503) << sequence.body;
  EXPECT_TRUE(retry_after(sequence));
  const auto move = api::read_tictactoe_move(nlohmann::json{{"board", "X........"}}, over_store, "r");
  ASSERT_FALSE(move.move) << "not the compiled-in example while the store cannot say whether it holds one";
  EXPECT_EQ(move.problem.status, 503) << move.problem.body;
  EXPECT_TRUE(retry_after(move.problem));
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(store.put(grammar_named("new", "n")));  // within the backoff

  ASSERT_TRUE(pg->start());
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  Expected<api::PutOutcome> back = Error{ErrorCode::unavailable, "not tried", {}};
  while (std::chrono::steady_clock::now() < give_up && !(back = store.put(grammar_named("new", "n"))))
    std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->created);
  EXPECT_TRUE(store.check());
  EXPECT_EQ(store.count(ResourceKind::grammar), 2u);
  EXPECT_EQ(get("never-loaded-here").status, 404);  // the database is back and knows it is absent
  const auto absent = api::answer_sequence_body(naming, over_store, "r");
  EXPECT_EQ(absent.status, 422) << absent.body;
  EXPECT_NE(absent.body.find("no stored grammar has the id or name 'never-loaded-here'"), std::string::npos)
      << absent.body;
}

}  // namespace
}  // namespace mpseq::testing
