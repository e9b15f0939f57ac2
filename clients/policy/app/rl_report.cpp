#include "clients/policy/app/rl_report.h"

#include "daemon/report/plot.h"

namespace uvd::policy {

void write_rl_curves(const std::string& path, const std::vector<CurvePoint>& curve,
                     const std::string& title) {
  report::LineSeries success, completion, episode_return;
  success.label = "success";
  success.colour = report::palette(0);
  completion.label = "completion";
  completion.colour = report::palette(1);
  completion.dashed = true;
  episode_return.label = "episode return";
  episode_return.colour = report::palette(2);
  for (const CurvePoint& p : curve) {
    const double x = static_cast<double>(p.env_steps);
    for (report::LineSeries* s : {&success, &completion, &episode_return}) s->x.push_back(x);
    success.y.push_back(p.success);
    completion.y.push_back(p.completion);
    episode_return.y.push_back(p.episode_return);
  }
  report::LinePlot fractions;
  fractions.title = title + ": training episodes (ground truth, never in the reward)";
  fractions.x_label = "environment steps";
  fractions.y_label = "fraction";
  // A little beyond [0, 1], so lines at 0 or 1 are not hidden by the axes.
  fractions.y_range = std::make_pair(-0.05, 1.05);
  fractions.series = {success, completion};
  fractions.size = {1600, 700};
  report::LinePlot returns;
  returns.title = "mean return of the training episodes";
  returns.x_label = "environment steps";
  returns.y_label = "return";
  returns.series = {episode_return};
  returns.size = {1600, 600};
  report::write_png(path, report::stack_vertically({report::render_line_plot(fractions),
                                                    report::render_line_plot(returns)}));
}

}  // namespace uvd::policy
