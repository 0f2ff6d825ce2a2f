// The internal force by deal.II's matrix-free machinery (FEEvaluation, sum factorisation), the
// alternative to Tumbler's own cell loop; the benchmark measures both and the tests hold them equal.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <sstream>

#include "liner_model_impl.h"

namespace tumbler::structure {

using namespace dealii;

namespace {

using Evaluation = FEEvaluation<3, 1, 2, 3, double>;

struct MatrixFreeForce {
  const LinerModel::Impl* model;
  mutable LinerModel::Impl::Inversion inverted;

  void cell_operation(const MatrixFree<3, double>& mf,
                      DistributedVector& dst,
                      const DistributedVector& src,
                      const std::pair<unsigned, unsigned>& range) const {
    Evaluation phi(mf);
    constexpr unsigned lanes = VectorizedArray<double>::size();
    for (unsigned batch = range.first; batch < range.second; ++batch) {
      phi.reinit(batch);
      phi.gather_evaluate(src, EvaluationFlags::gradients);
      const unsigned filled = mf.n_active_entries_per_cell_batch(batch);
      Mat3 F[lanes][detail::kQuadPoints], P[lanes][detail::kQuadPoints];
      double jxw[lanes][detail::kQuadPoints];
      for (unsigned q = 0; q < phi.n_q_points; ++q) {
        const auto grad = phi.get_gradient(q);  // grad[c][d] = du_c / dX_d
        const auto w = phi.JxW(q);
        for (unsigned lane = 0; lane < filled; ++lane) {
          for (unsigned c = 0; c < 3; ++c)
            for (unsigned d = 0; d < 3; ++d)
              F[lane][q].m[3 * c + d] = (c == d ? 1.0 : 0.0) + grad[c][d][lane];
          jxw[lane][q] = w[lane];
        }
      }
      for (unsigned lane = 0; lane < filled; ++lane) {
        const auto cell = mf.get_cell_iterator(batch, lane);
        const MaterialConstants& mat = model->materials[cell->material_id() - 1];
        const int bad =
            detail::effective_stress(mat, model->mean_dilatation, F[lane], jxw[lane], P[lane]);
        if (bad >= 0) {
          // Recorded, not thrown: cell_loop's ghost exchange must finish on every rank.
          if (inverted.cell < 0) {
            const Point<3> x = cell->center();
            inverted.cell = batch;
            inverted.q = bad;
            inverted.where = Vector3{x[0], x[1], x[2]};
          }
          for (unsigned q = 0; q < detail::kQuadPoints; ++q)
            P[lane][q] = zero<double>();
        }
      }
      for (unsigned q = 0; q < phi.n_q_points; ++q) {
        Tensor<1, 3, Tensor<1, 3, VectorizedArray<double>>> stress;
        for (unsigned lane = 0; lane < filled; ++lane)
          for (unsigned c = 0; c < 3; ++c)
            for (unsigned d = 0; d < 3; ++d)
              stress[c][d][lane] = P[lane][q].m[3 * c + d];
        phi.submit_gradient(stress, q);
      }
      phi.integrate_scatter(EvaluationFlags::gradients, dst);
    }
  }
};

}  // namespace

void LinerModel::Impl::setup_matrix_free() {
  AffineConstraints<double> none;
  none.reinit(relevant_dofs);
  none.close();
  MatrixFree<3, double>::AdditionalData data;
  data.tasks_parallel_scheme = MatrixFree<3, double>::AdditionalData::none;
  data.mapping_update_flags = update_gradients | update_JxW_values;
  matrix_free = std::make_unique<MatrixFree<3, double>>();
  matrix_free->reinit(mapping, dof_handler, none, QGauss<1>(2), data);
  // Every state vector shares the matrix-free partitioner (owned DoFs and the ghosts that the
  // owned cells touch), so both force methods read the same vectors.
  partitioner = matrix_free->get_vector_partitioner();
}

void LinerModel::Impl::model_force_matrix_free(const DistributedVector& uu,
                                               DistributedVector& out) const {
  MatrixFreeForce op{this, {}};
  matrix_free->cell_loop(&MatrixFreeForce::cell_operation, &op, out, uu, true);
  raise_if_inverted(op.inverted);
}

}  // namespace tumbler::structure
