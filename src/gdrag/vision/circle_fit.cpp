#include "gdrag/vision/circle_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

namespace gdrag::vision {

namespace {

constexpr double kStepPx = 0.25;          // sampling step along a ray
constexpr double kMinStepPerPx = 0.01;    // weakest edge taken: 1 % of full scale per px
constexpr double kNarrowHalfWidth = 2.5;  // second pass: the guess is then within a pixel
constexpr double kNarrowTolerance = 1.0;  // second pass: points off by more carry no weight
constexpr double kSurfaceMarginPx = 1.5;  // edge points this close above the surface are its own

// Bilinear interpolation in a CV_32F image; the caller keeps (x, y) inside.
double sample(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0;
  const double fy = y - y0;
  const float* row0 = image.ptr<float>(y0);
  const float* row1 = image.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * row0[x0] + fx * row0[x0 + 1]) +
         fy * ((1 - fx) * row1[x0] + fx * row1[x0 + 1]);
}

bool inside(const cv::Mat& image, cv::Point2d p) {
  return p.x >= 0 && p.y >= 0 && p.x < image.cols - 1 && p.y < image.rows - 1;
}

// The radius of the strongest step along one ray, or nothing: the peak of the radial intensity
// gradient, located by a least-squares parabola through the samples within a pixel of the
// largest one.
std::optional<double> edge_radius(const EdgeImage& edges, cv::Point2d centre, cv::Point2d direction,
                                  double r_min, double r_max) {
  const cv::Mat& gx = edges.gradient_x;
  const cv::Mat& gy = edges.gradient_y;
  if (!inside(gx, centre + direction * r_min) || !inside(gx, centre + direction * r_max)) {
    return std::nullopt;
  }
  const int n = static_cast<int>(std::ceil((r_max - r_min) / kStepPx)) + 1;
  std::vector<double> slope(n);  // d intensity / d r, per px
  for (int j = 0; j < n; ++j) {
    const cv::Point2d p = centre + direction * (r_min + j * kStepPx);
    slope[j] = sample(gx, p.x, p.y) * direction.x + sample(gy, p.x, p.y) * direction.y;
  }
  const long peak = std::max_element(slope.begin(), slope.end(),
                                     [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                    slope.begin();
  if (std::abs(slope[peak]) < kMinStepPerPx) return std::nullopt;
  constexpr int kHalf = static_cast<int>(1.0 / kStepPx);
  if (peak < kHalf || peak + kHalf >= n) return std::nullopt;  // the step is not inside the annulus
  // Parabola a + b·u + c·u² through (u_j, slope_j), u = j − peak: symmetric samples make the
  // normal equations for b and c decouple.
  double su2 = 0, su4 = 0, sy = 0, suy = 0, su2y = 0;
  const double sign = slope[peak] > 0 ? 1.0 : -1.0;
  for (int u = -kHalf; u <= kHalf; ++u) {
    const double y = sign * slope[peak + u];
    su2 += u * u;
    su4 += u * u * u * u;
    sy += y;
    suy += u * y;
    su2y += u * u * y;
  }
  const double m = 2 * kHalf + 1;
  const double b = suy / su2;
  const double c = (m * su2y - su2 * sy) / (m * su4 - su2 * su2);
  if (c >= 0) return std::nullopt;  // no maximum
  const double offset =
      std::clamp(-b / (2 * c), -static_cast<double>(kHalf), static_cast<double>(kHalf));
  return r_min + (peak + offset) * kStepPx;
}

double tukey_weight(double residual, double tolerance) {
  const double u = residual / tolerance;
  return std::abs(u) >= 1.0 ? 0.0 : (1 - u * u) * (1 - u * u);
}

// The longest run of accepted rays around the circle, bridging gaps of a few rays (10°).
double longest_arc(const std::vector<bool>& accepted) {
  const int n = static_cast<int>(accepted.size());
  const int max_gap = std::max(2, n / 36);
  if (std::all_of(accepted.begin(), accepted.end(), [](bool a) { return a; })) return 1.0;
  const auto first_gap = std::find(accepted.begin(), accepted.end(), false) - accepted.begin();
  int best = 0;
  int run = 0;  // length of the current arc, gaps inside it included
  int gap = 0;
  // Start just after a rejected ray so that an arc through ray 0 is counted whole.
  for (int k = 1; k <= n; ++k) {
    if (accepted[(first_gap + k) % n]) {
      run += gap + 1;
      gap = 0;
      best = std::max(best, run);
    } else if (++gap > max_gap) {
      run = 0;
      gap = 0;
    }
  }
  return std::min(1.0, static_cast<double>(best) / n);
}

}  // namespace

int ray_count(double radius_px) {
  return std::max(32, static_cast<int>(std::lround(2 * std::numbers::pi * radius_px)));
}

EdgeImage make_edge_image(const cv::Mat& gray, double smoothing_px) {
  EdgeImage edges;
  cv::Mat smoothed;
  cv::GaussianBlur(gray, smoothed, cv::Size(0, 0), smoothing_px);
  // Sobel's 3×3 kernel sums to 8 times the central difference: scale to intensity per px.
  cv::Sobel(smoothed, edges.gradient_x, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(smoothed, edges.gradient_y, CV_32F, 0, 1, 3, 1.0 / 8);
  edges.smoothed = smoothed;
  return edges;
}

std::vector<EdgePoint> find_edge_points(const EdgeImage& edges, cv::Point2d centre,
                                        double radius_px, double half_width, int rays,
                                        std::optional<double> hidden_below_y) {
  // The surface line is an edge of its own, spread over about a pixel by the smoothing.
  const double last_visible_y = hidden_below_y.value_or(edges.gradient_x.rows) - kSurfaceMarginPx;
  const double r_min = std::max(1.0, radius_px - half_width);
  const double r_max = radius_px + half_width;
  std::vector<EdgePoint> points;
  points.reserve(rays);
  for (int k = 0; k < rays; ++k) {
    const double angle = 2 * std::numbers::pi * k / rays;
    const cv::Point2d direction(std::cos(angle), std::sin(angle));
    const auto r = edge_radius(edges, centre, direction, r_min, r_max);
    if (!r) continue;
    const cv::Point2d point = centre + direction * *r;
    if (point.y < last_visible_y) points.push_back({point, k});
  }
  return points;
}

std::optional<CircleFit> fit_fixed_radius(const std::vector<EdgePoint>& points, cv::Point2d guess,
                                          double radius_px, double tolerance_px, int rays) {
  // Gauss–Newton on r_i(c) = |p_i − c| − R with weights recomputed each step (IRLS).
  cv::Point2d centre = guess;
  constexpr int kMaxIterations = 50;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    cv::Matx22d normal = cv::Matx22d::zeros();
    cv::Vec2d rhs(0, 0);
    int weighted = 0;
    for (const EdgePoint& point : points) {
      const cv::Point2d d = point.position - centre;
      const double distance = std::hypot(d.x, d.y);
      if (distance == 0.0) continue;
      const double w = tukey_weight(distance - radius_px, tolerance_px);
      if (w == 0.0) continue;
      const cv::Vec2d u(d.x / distance, d.y / distance);
      normal += w * u * u.t();
      rhs += w * (distance - radius_px) * u;
      ++weighted;
    }
    // A short arc leaves the normal matrix near singular: the centre is then not pinned down.
    const double det = normal(0, 0) * normal(1, 1) - normal(0, 1) * normal(1, 0);
    if (weighted < 5 || det < 1e-9 * weighted * weighted) return std::nullopt;
    const cv::Point2d step((normal(1, 1) * rhs[0] - normal(0, 1) * rhs[1]) / det,
                           (normal(0, 0) * rhs[1] - normal(1, 0) * rhs[0]) / det);
    centre += step;
    if (std::hypot(step.x, step.y) < 1e-6) break;
  }

  CircleFit fit;
  fit.centre = centre;
  std::vector<bool> accepted(rays, false);
  std::vector<double> distances;
  double squared_residual_sum = 0.0;
  for (const EdgePoint& point : points) {
    const double distance = cv::norm(point.position - centre);
    const double residual = distance - radius_px;
    if (std::abs(residual) >= tolerance_px) continue;
    accepted.at(point.ray) = true;
    distances.push_back(distance);
    squared_residual_sum += residual * residual;
  }
  fit.accepted_points = static_cast<int>(distances.size());
  if (fit.accepted_points < 5) return std::nullopt;
  // The median: robust to the few texture points that the wide first pass lets through.
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  fit.radius_px = distances[distances.size() / 2];
  fit.rms_px = std::sqrt(squared_residual_sum / fit.accepted_points);
  fit.score = longest_arc(accepted);
  return fit;
}

std::optional<CircleFit> refine_circle(const EdgeImage& edges, cv::Point2d guess,
                                       const CircleFitSettings& settings) {
  const double radius = settings.radius_px;
  const int rays = ray_count(radius);
  const double wide = std::max(settings.search_px, kNarrowHalfWidth);
  auto coarse =
      fit_fixed_radius(find_edge_points(edges, guess, radius, wide, rays, settings.hidden_below_y),
                       guess, radius, wide, rays);
  if (!coarse) return std::nullopt;
  // Where the whole rim is seen its radius is measured, not assumed: a nominal radius a few
  // per cent off (the scale's calibration) would otherwise put every edge outside the narrow
  // tolerance. A partial arc cannot tell radius from centre, so there it stays fixed.
  const double narrow_radius = coarse->score == 1.0 ? coarse->radius_px : radius;
  return fit_fixed_radius(find_edge_points(edges, coarse->centre, narrow_radius, kNarrowHalfWidth,
                                           rays, settings.hidden_below_y),
                          coarse->centre, narrow_radius, kNarrowTolerance, rays);
}

}  // namespace gdrag::vision
